//! Task configs: any text either parses into a validated `TaskConfig` or is refused with a
//! `ConfigError` — never a panic. Accepted configs round-trip through their resolved TOML.
#![no_main]

use cojump::config::TaskConfig;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(cfg) = TaskConfig::parse(text, "fuzz", None) {
        let again = TaskConfig::parse(&cfg.to_toml(), "fuzz-resolved", None)
            .expect("a resolved config parses");
        assert_eq!(again.env, cfg.env);
        assert_eq!(again.curriculum, cfg.curriculum);
    }
});
