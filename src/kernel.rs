//! TEMPORARY stand-in (replaced by the kernel branch).
pub trait Kernel: Send + Sync {
    fn w(&self, r: f64, h: f64) -> f64;
    fn dw(&self, r: f64, h: f64) -> f64;
    fn w_dw(&self, r: f64, h: f64) -> (f64, f64) {
        (self.w(r, h), self.dw(r, h))
    }
    fn support(&self) -> f64 {
        2.0
    }
}
#[derive(Debug, Clone)]
pub struct CubicSpline {
    dim: usize,
    sigma: f64,
}
impl CubicSpline {
    pub fn new(dim: usize) -> Self {
        let sigma = match dim {
            1 => 2.0 / 3.0,
            2 => 10.0 / (7.0 * std::f64::consts::PI),
            _ => 1.0 / std::f64::consts::PI,
        };
        CubicSpline { dim, sigma }
    }
}
impl Kernel for CubicSpline {
    fn w(&self, r: f64, h: f64) -> f64 {
        let q = r / h;
        let n = self.sigma / h.powi(self.dim as i32);
        if q < 1.0 {
            n * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            n * 0.25 * (2.0 - q).powi(3)
        } else {
            0.0
        }
    }
    fn dw(&self, r: f64, h: f64) -> f64 {
        let q = r / h;
        let n = self.sigma / h.powi(self.dim as i32 + 1);
        if q < 1.0 {
            n * (-3.0 * q + 2.25 * q * q)
        } else if q < 2.0 {
            -n * 0.75 * (2.0 - q).powi(2)
        } else {
            0.0
        }
    }
}
