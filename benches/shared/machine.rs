//! The machine a bench ran on, for its tables: the CPU's model and the SIMD width its
//! kernels use (the peers' speed changes some 3× between AVX2 and AVX-512).

/// `model name` of `/proc/cpuinfo` with its family and model numbers, and the widest vector
/// instructions it has: "AMD EPYC (family 26, model 2), AVX-512 (16 f32 lanes)".
pub(crate) fn describe() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let field = |name: &str| {
        info.lines()
            .find(|l| l.split(':').next().is_some_and(|k| k.trim() == name))
            .and_then(|l| l.split_once(':'))
            .map_or(String::from("?"), |(_, v)| v.trim().to_string())
    };
    let flags = field("flags");
    let has = |f: &str| flags.split_whitespace().any(|x| x == f);
    let simd = if has("avx512f") {
        "AVX-512 (16 f32 lanes)"
    } else if has("avx2") {
        "AVX2 (8 f32 lanes)"
    } else {
        "SSE (4 f32 lanes)"
    };
    format!(
        "{} (family {}, model {}), {simd}, {} cores",
        field("model name"),
        field("cpu family"),
        field("model"),
        std::thread::available_parallelism().map_or(0, std::num::NonZero::get)
    )
}
