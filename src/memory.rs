//! The process's resident memory, from Linux's /proc/self/status (None
//! elsewhere): what a benchmark reports as the solver's footprint.

/// VmRSS (resident now) or VmHWM (peak since start or the last reset), in bytes.
fn status_bytes(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|line| line.starts_with(field))?;
    let kib: u64 = line[field.len()..]
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kib * 1024)
}

/// The resident memory now (VmRSS), in bytes.
pub fn resident_bytes() -> Option<u64> {
    status_bytes("VmRSS:")
}

/// The peak resident memory (VmHWM) since start or the last `reset_peak`,
/// in bytes.
pub fn peak_resident_bytes() -> Option<u64> {
    status_bytes("VmHWM:")
}

/// Starts the peak over from what is resident now, so that a later peak
/// measures what came after (Linux ≥ 4.0); false where it cannot.
pub fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_allocation_raises_the_peak() {
        if !reset_peak() {
            return; // not Linux: nothing to read
        }
        let before = resident_bytes().unwrap();
        // written page by page and kept visible, so that it is not optimised away
        let block = std::hint::black_box(vec![1u8; 64 << 20]);
        let peak = peak_resident_bytes().unwrap();
        assert!(
            peak >= before + (60 << 20),
            "peak {peak} after 64 MiB on {before}"
        );
        drop(block);
    }
}
