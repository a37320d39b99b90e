//! The URDF loader must never panic: any byte string either loads or is refused with an
//! error; a model that loads must survive its own algorithms (results may be non-finite for
//! degenerate but valid trees, never a panic).
#![no_main]

use cojump_core::aba::aba;
use cojump_core::crba::{crba, factorize_mass_matrix};
use cojump_core::{Data, LegMap, Model};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let text = String::from_utf8_lossy(bytes);
    let Ok(model) = Model::from_urdf_str(&text) else {
        return;
    };
    let _ = LegMap::new(&model);
    let mut data = Data::new(&model);
    let q = model.neutral();
    let v = vec![0.1; model.nv];
    let tau = vec![1.0; model.nv];
    let _ = aba(&model, &mut data, &q, &v, &tau, None);
    if crba(&model, &mut data, &q).is_ok() {
        factorize_mass_matrix(&model, &mut data);
    }
});
