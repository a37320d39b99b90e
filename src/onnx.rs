//! ONNX export of an actor ([`MlpPolicy`]): `obs [batch, 52] → action [batch, 12]`, the mean
//! (deterministic) action, with the observation normaliser inside the graph, for deployment
//! stacks that run ONNX (onnxruntime, TensorRT, OpenVINO, …).
//!
//! The graph is the [`MlpPolicy`] forward pass node for node, in f32:
//! `Sub(mean) → Div(denom) → Clip(±clip)`, then per layer `Gemm(W, b, transB = 1)` with `Elu`
//! (α = 1) between layers. The batch dimension is symbolic (`batch`). Opset 17, IR version 8.
//!
//! The protobuf is written by a small encoder here rather than by a crate: the model needs six
//! ONNX messages and four wire types, the ONNX schema's field numbers are frozen by its
//! compatibility rules, and the crates that generate ONNX bindings pull in a protobuf code
//! generator (and `protoc` or a large generated file) for what is ~150 lines of encoding.

use std::path::Path;

use cojump_core::policy::MlpPolicy;

use crate::cli::CliError;

/// ONNX's `TensorProto.DataType.FLOAT`.
const FLOAT: i64 = 1;
/// `AttributeProto.AttributeType` values.
const ATTR_FLOAT: i64 = 1;
const ATTR_INT: i64 = 2;
/// The operator set the graph uses (every op here has had its current form since opset 13).
pub const OPSET: i64 = 17;
/// The IR version that goes with [`OPSET`].
pub const IR_VERSION: i64 = 8;
/// The graph's input and output names.
pub const INPUT: &str = "obs";
/// See [`INPUT`].
pub const OUTPUT: &str = "action";

/// One protobuf message being written (fields in the order they are added).
#[derive(Default)]
struct Msg(Vec<u8>);

impl Msg {
    fn varint(&mut self, mut v: u64) {
        while v >= 0x80 {
            self.0.push((v as u8) | 0x80);
            v >>= 7;
        }
        self.0.push(v as u8);
    }

    fn key(&mut self, field: u32, wire: u8) {
        self.varint(u64::from(field) << 3 | u64::from(wire));
    }

    /// An `int32` / `int64` / enum field (wire type 0; negative values as 10-byte varints).
    fn int(&mut self, field: u32, v: i64) -> &mut Self {
        self.key(field, 0);
        self.varint(v as u64);
        self
    }

    /// A `float` field (wire type 5).
    fn float(&mut self, field: u32, v: f32) -> &mut Self {
        self.key(field, 5);
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `bytes` / `string` / message field (wire type 2).
    fn bytes(&mut self, field: u32, b: &[u8]) -> &mut Self {
        self.key(field, 2);
        self.varint(b.len() as u64);
        self.0.extend_from_slice(b);
        self
    }

    fn str(&mut self, field: u32, s: &str) -> &mut Self {
        self.bytes(field, s.as_bytes())
    }

    fn msg(&mut self, field: u32, m: &Msg) -> &mut Self {
        self.bytes(field, &m.0)
    }
}

/// `TensorProto` of f32 values with `dims` (`[]` for a scalar), as little-endian raw data.
fn tensor(name: &str, dims: &[usize], values: &[f32]) -> Msg {
    let mut t = Msg::default();
    for &d in dims {
        t.int(1, d as i64);
    }
    t.int(2, FLOAT).str(8, name);
    let raw: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
    t.bytes(9, &raw);
    t
}

/// `ValueInfoProto` of an f32 tensor `[batch, width]`.
fn value_info(name: &str, width: usize) -> Msg {
    let mut batch = Msg::default();
    batch.str(2, "batch");
    let mut feat = Msg::default();
    feat.int(1, width as i64);
    let mut shape = Msg::default();
    shape.msg(1, &batch).msg(1, &feat);
    let mut tensor_type = Msg::default();
    tensor_type.int(1, FLOAT).msg(2, &shape);
    let mut ty = Msg::default();
    ty.msg(1, &tensor_type);
    let mut v = Msg::default();
    v.str(1, name).msg(2, &ty);
    v
}

/// `NodeProto`; `attrs` are `(name, value)` with value an int or a float attribute.
fn node(op: &str, name: &str, inputs: &[&str], output: &str, attrs: &[(&str, Attr)]) -> Msg {
    let mut n = Msg::default();
    for i in inputs {
        n.str(1, i);
    }
    n.str(2, output).str(3, name).str(4, op);
    for (k, v) in attrs {
        let mut a = Msg::default();
        a.str(1, k);
        match *v {
            Attr::Float(f) => a.float(2, f).int(20, ATTR_FLOAT),
            Attr::Int(i) => a.int(3, i).int(20, ATTR_INT),
        };
        n.msg(5, &a);
    }
    n
}

#[derive(Clone, Copy)]
enum Attr {
    Float(f32),
    Int(i64),
}

/// The ONNX model (serialised `ModelProto`) of `policy`; `name` names the graph (e.g.
/// `"launcher"`).
pub fn policy_to_onnx(policy: &MlpPolicy, name: &str) -> Vec<u8> {
    let sizes = policy.sizes();
    let layers = sizes.len() - 1;
    let (mean, denom, clip) = policy.normalizer();
    let mut g = Msg::default();
    g.msg(
        1,
        &node(
            "Sub",
            "normalize_sub",
            &[INPUT, "obs_mean"],
            "obs_centred",
            &[],
        ),
    );
    g.msg(
        1,
        &node(
            "Div",
            "normalize_div",
            &["obs_centred", "obs_denom"],
            "obs_scaled",
            &[],
        ),
    );
    g.msg(
        1,
        &node(
            "Clip",
            "normalize_clip",
            &["obs_scaled", "clip_min", "clip_max"],
            "x0",
            &[],
        ),
    );
    for l in 0..layers {
        let last = l + 1 == layers;
        let (x, w, b) = (format!("x{l}"), format!("w{l}"), format!("b{l}"));
        let y = if last {
            OUTPUT.to_string()
        } else {
            format!("linear{l}")
        };
        g.msg(
            1,
            &node(
                "Gemm",
                &format!("gemm{l}"),
                &[&x, &w, &b],
                &y,
                &[("transB", Attr::Int(1))],
            ),
        );
        if !last {
            g.msg(
                1,
                &node(
                    "Elu",
                    &format!("elu{l}"),
                    &[&y],
                    &format!("x{}", l + 1),
                    &[("alpha", Attr::Float(1.0))],
                ),
            );
        }
    }
    g.str(2, name);
    g.msg(5, &tensor("obs_mean", &[sizes[0]], mean));
    g.msg(5, &tensor("obs_denom", &[sizes[0]], denom));
    g.msg(5, &tensor("clip_min", &[], &[-clip]));
    g.msg(5, &tensor("clip_max", &[], &[clip]));
    for l in 0..layers {
        let (w, b) = policy.layer(l);
        g.msg(5, &tensor(&format!("w{l}"), &[sizes[l + 1], sizes[l]], w));
        g.msg(5, &tensor(&format!("b{l}"), &[sizes[l + 1]], b));
    }
    g.str(
        10,
        "cojump actor: obs -> mean action; normalised obs = clip((obs - mean) / denom, ±clip)",
    );
    g.msg(11, &value_info(INPUT, sizes[0]));
    g.msg(12, &value_info(OUTPUT, sizes[layers]));

    let mut opset = Msg::default();
    opset.str(1, "").int(2, OPSET);
    let mut m = Msg::default();
    m.int(1, IR_VERSION)
        .str(2, "cojump")
        .str(3, env!("CARGO_PKG_VERSION"))
        .msg(7, &g)
        .msg(8, &opset);
    m.0
}

/// Writes `launcher.onnx` and `jumper.onnx` next to the `.cjpol` actors that `cojump export`
/// wrote into `dir`; returns their paths.
///
/// # Errors
/// An actor that cannot be read, or a file that cannot be written (one line naming the file).
pub fn export_dir(dir: &Path) -> Result<Vec<String>, CliError> {
    let mut files = Vec::new();
    for name in ["launcher", "jumper"] {
        let src = dir.join(format!("{name}.cjpol"));
        let bytes = std::fs::read(&src).map_err(|e| CliError(format!("{}: {e}", src.display())))?;
        let pol = MlpPolicy::from_bytes(&bytes)
            .map_err(|e| CliError(format!("{}: {e}", src.display())))?;
        let path = dir.join(format!("{name}.onnx"));
        crate::cli::sim::write_atomic_bytes(&path, &policy_to_onnx(&pol, name))?;
        files.push(path.display().to_string());
    }
    Ok(files)
}

/// `cojump export [--onnx]`: [`crate::cli::train::export`], then with `onnx` [`export_dir`];
/// returns `{"files": [...]}`, every file written.
///
/// # Errors
/// Those of both.
#[cfg(feature = "native")]
pub fn export(
    checkpoints: &[std::path::PathBuf],
    out: &Path,
    onnx: bool,
) -> Result<serde_json::Value, CliError> {
    let mut doc = crate::cli::train::export(checkpoints, out)?;
    if onnx {
        let files = export_dir(out)?;
        if let Some(list) = doc["files"].as_array_mut() {
            list.extend(files.into_iter().map(serde_json::Value::from));
        }
    }
    Ok(doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One decoded protobuf field: `(field number, varint value or payload)`.
    #[derive(Debug, Clone, PartialEq)]
    enum Field {
        Int(u64),
        Fixed32(u32),
        Bytes(Vec<u8>),
    }

    fn varint(b: &[u8], pos: &mut usize) -> u64 {
        let mut v = 0u64;
        let mut shift = 0;
        loop {
            let x = b[*pos];
            *pos += 1;
            v |= u64::from(x & 0x7f) << shift;
            if x < 0x80 {
                return v;
            }
            shift += 7;
        }
    }

    /// Decodes one message's fields (a test-only reader: wire types 0, 2 and 5).
    fn decode(b: &[u8]) -> Vec<(u32, Field)> {
        let mut out = Vec::new();
        let mut pos = 0;
        while pos < b.len() {
            let key = varint(b, &mut pos);
            let field = (key >> 3) as u32;
            let f = match key & 7 {
                0 => Field::Int(varint(b, &mut pos)),
                2 => {
                    let n = varint(b, &mut pos) as usize;
                    pos += n;
                    Field::Bytes(b[pos - n..pos].to_vec())
                }
                5 => {
                    pos += 4;
                    Field::Fixed32(u32::from_le_bytes(b[pos - 4..pos].try_into().unwrap()))
                }
                w => panic!("unexpected wire type {w}"),
            };
            out.push((field, f));
        }
        assert_eq!(pos, b.len(), "message overran its length");
        out
    }

    fn all(fields: &[(u32, Field)], n: u32) -> Vec<Vec<u8>> {
        fields
            .iter()
            .filter(|(k, _)| *k == n)
            .filter_map(|(_, f)| match f {
                Field::Bytes(b) => Some(b.clone()),
                _ => None,
            })
            .collect()
    }

    fn text(fields: &[(u32, Field)], n: u32) -> Vec<String> {
        all(fields, n)
            .into_iter()
            .map(|b| String::from_utf8(b).unwrap())
            .collect()
    }

    fn policy() -> MlpPolicy {
        let sizes = vec![5, 4, 3, 2];
        let weights = (0..3)
            .map(|l| {
                (0..sizes[l] * sizes[l + 1])
                    .map(|i| (i as f32 * 0.37 + l as f32).sin())
                    .collect()
            })
            .collect();
        let biases = (0..3)
            .map(|l| (0..sizes[l + 1]).map(|i| i as f32 * -0.1).collect())
            .collect();
        MlpPolicy::new(
            sizes,
            weights,
            biases,
            vec![0.5, -1.0, 0.0, 2.0, 3.0],
            vec![1.0, 2.0, 0.5, 4.0, 1.5],
            5.0,
        )
        .unwrap()
    }

    #[test]
    fn the_model_holds_the_policy_node_for_node() {
        let p = policy();
        let model = decode(&policy_to_onnx(&p, "jumper"));
        assert!(model.contains(&(1, Field::Int(IR_VERSION as u64))));
        let opset = decode(&all(&model, 8)[0]);
        assert!(opset.contains(&(2, Field::Int(OPSET as u64))));
        let graph = decode(&all(&model, 7)[0]);
        assert_eq!(text(&graph, 2), ["jumper"]);

        let nodes: Vec<Vec<(u32, Field)>> = all(&graph, 1).iter().map(|n| decode(n)).collect();
        let ops: Vec<String> = nodes.iter().map(|n| text(n, 4)[0].clone()).collect();
        assert_eq!(
            ops,
            ["Sub", "Div", "Clip", "Gemm", "Elu", "Gemm", "Elu", "Gemm"]
        );
        // Each node reads what the one before it wrote; the last writes the graph's output.
        for k in 1..nodes.len() {
            assert_eq!(text(&nodes[k], 1)[0], text(&nodes[k - 1], 2)[0], "node {k}");
        }
        assert_eq!(text(&nodes[7], 2), [OUTPUT]);
        assert_eq!(text(&nodes[0], 1)[0], INPUT);
        // Gemm multiplies by Wᵀ (the policy's rows are outputs).
        let gemm_attr = decode(&all(&nodes[3], 5)[0]);
        assert_eq!(text(&gemm_attr, 1), ["transB"]);
        assert!(gemm_attr.contains(&(3, Field::Int(1))));

        // The initializers are the policy's parameters, bit for bit, with their shapes.
        let inits: Vec<Vec<(u32, Field)>> = all(&graph, 5).iter().map(|t| decode(t)).collect();
        let find = |name: &str| {
            inits
                .iter()
                .find(|t| text(t, 8) == [name])
                .unwrap_or_else(|| panic!("{name} missing"))
                .clone()
        };
        let floats = |t: &[(u32, Field)]| -> Vec<f32> {
            all(t, 9)[0]
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect()
        };
        let dims = |t: &[(u32, Field)]| -> Vec<u64> {
            t.iter()
                .filter_map(|(k, f)| match (k, f) {
                    (1, Field::Int(d)) => Some(*d),
                    _ => None,
                })
                .collect()
        };
        let (mean, denom, clip) = p.normalizer();
        assert_eq!(floats(&find("obs_mean")), mean);
        assert_eq!(floats(&find("obs_denom")), denom);
        assert_eq!(floats(&find("clip_max")), [clip]);
        assert_eq!(floats(&find("clip_min")), [-clip]);
        assert!(dims(&find("clip_max")).is_empty(), "a scalar");
        for l in 0..3 {
            let (w, b) = p.layer(l);
            let wt = find(&format!("w{l}"));
            assert_eq!(floats(&wt), w);
            assert_eq!(
                dims(&wt),
                [p.sizes()[l + 1] as u64, p.sizes()[l] as u64],
                "layer {l}"
            );
            assert_eq!(floats(&find(&format!("b{l}"))), b);
        }

        // Input and output: [batch (symbolic), width].
        for (field, name, width) in [(11, INPUT, 5u64), (12, OUTPUT, 2)] {
            let v = decode(&all(&graph, field)[0]);
            assert_eq!(text(&v, 1), [name]);
            let tensor_type = decode(&all(&decode(&all(&v, 2)[0]), 1)[0]);
            assert!(tensor_type.contains(&(1, Field::Int(FLOAT as u64))));
            let shape = decode(&all(&tensor_type, 2)[0]);
            let d: Vec<Vec<(u32, Field)>> = all(&shape, 1).iter().map(|x| decode(x)).collect();
            assert_eq!(text(&d[0], 2), ["batch"]);
            assert_eq!(d[1], [(1, Field::Int(width))]);
        }
    }

    #[test]
    fn varints_match_the_protobuf_encoding() {
        let mut m = Msg::default();
        m.int(1, 300);
        assert_eq!(m.0, [0x08, 0xac, 0x02]);
        let mut m = Msg::default();
        m.int(2, -1);
        assert_eq!(m.0.len(), 11, "negative int64: key + 10 bytes");
        let mut m = Msg::default();
        m.str(2, "testing");
        assert_eq!(m.0, b"\x12\x07testing");
        let mut m = Msg::default();
        m.float(2, 1.0);
        assert_eq!(m.0, [0x15, 0, 0, 0x80, 0x3f]);
    }
}
