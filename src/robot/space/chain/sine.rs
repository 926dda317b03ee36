//! Sine and cosine for the checks' forward kinematics ([`sin_cos`]), and the type that says
//! which one a chain takes ([`SinCos`]).

/// Where the forward kinematics takes sine and cosine from (a type, so that it is inlined).
pub(super) trait SinCos {
    /// `(sin x, cos x)`.
    fn sin_cos(x: f64) -> (f64, f64);
}

/// [`sin_cos`].
pub(super) struct Quick;

impl SinCos for Quick {
    #[inline(always)]
    fn sin_cos(x: f64) -> (f64, f64) {
        sin_cos(x)
    }
}

/// `(sin x, cos x)`, within about an ulp of the correctly rounded values: Cody–Waite
/// reduction by π/2 and musl's (fdlibm's) kernels on `[−π/4, π/4]`; the library's
/// `sin_cos` beyond `|x| ≥ 2^19·π/2` (far beyond any joint limit) and for NaN or infinity.
// fdlibm's constants as published.
#[allow(clippy::excessive_precision)]
#[inline(always)]
pub(super) fn sin_cos(x: f64) -> (f64, f64) {
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17; // the first 33 bits of π/2
    const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11; // π/2 − PIO2_1
    const TO_INT: f64 = 1.5 / f64::EPSILON;
    if x.is_nan() || x.abs() >= 823_550.0 {
        return x.sin_cos();
    }
    // n = round(x / (π/2)); n·PIO2_1 is exact (n has at most 20 bits).
    let n = (x * INV_PIO2 + TO_INT) - TO_INT;
    let r = x - n * PIO2_1;
    let w = n * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    quadrant((n as i64 & 3) as u64, s, c)
}

/// `(sin, cos)` of `x + q·π/2` from `(s, c) = (sin x, cos x)`: `(s, c)`, `(c, −s)`,
/// `(−s, −c)`, `(−c, s)` for `q` = 0 … 3, without a branch (a sign flip is the negation).
#[inline(always)]
pub(super) fn quadrant(q: u64, s: f64, c: f64) -> (f64, f64) {
    let (a, b) = if q & 1 == 1 { (c, s) } else { (s, c) };
    let flip = |x: f64, negative: u64| f64::from_bits(x.to_bits() ^ (negative << 62));
    (flip(a, q & 2), flip(b, (q + 1) & 2))
}

/// musl's `__sin(x, y, 1)`: `sin(x + y)` for `|x| ≤ π/4`, `|y|` below half an ulp of `x`.
#[allow(clippy::excessive_precision)]
#[inline]
pub(super) fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// musl's `__cos(x, y)`: `cos(x + y)` for `|x| ≤ π/4`, `|y|` below half an ulp of `x`.
#[allow(clippy::excessive_precision)]
#[inline]
pub(super) fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}
