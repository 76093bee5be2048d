//! The GUID that ties an FMU's modelDescription.xml to the model and data files it packs.

/// GUID of a model without data files: [`package_guid`] with no resources.
pub fn model_guid(model_bytes: &[u8]) -> String {
    package_guid(model_bytes, &[])
}

/// GUID of a packed model: a hash of the runtime's version, the model file's bytes and every
/// packed data file's name (inside `resources/`) and bytes, in name order, formatted as a UUID.
/// The packager writes it to modelDescription.xml; fmi2Instantiate recomputes it from
/// `resources/` and refuses a mismatch, so a replaced data file is refused like a replaced
/// model. Without data files it is the hash of the model alone (model JSON never holds a NUL
/// byte, so the separator below cannot be forged by the model's bytes).
pub fn package_guid(model_bytes: &[u8], resources: &[(String, Vec<u8>)]) -> String {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    h.update(b"guideway-runtime-");
    h.update(env!("CARGO_PKG_VERSION").as_bytes());
    h.update([0u8]);
    h.update(model_bytes);
    let mut sorted: Vec<&(String, Vec<u8>)> = resources.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    for (name, data) in sorted {
        h.update(b"\0resource\0");
        h.update((name.len() as u64).to_le_bytes());
        h.update(name.as_bytes());
        h.update((data.len() as u64).to_le_bytes());
        h.update(data);
    }
    let d = h.finalize();
    let x: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}
