//! How a family's [`Row`] crosses ranks (issue 17, docs/mpi.md): as
//! 64-bit words, bit for bit, so the rows an MPI run gathers are the rows
//! the serial run computes.

use crate::parallel::Exchange;

use super::Row;

// The destructuring names every field (no `..`): a field added to `Row`
// does not compile until it crosses ranks too.
impl Exchange for Row {
    const WORDS: usize = 14;
    fn pack(&self, out: &mut Vec<u64>) {
        let Row {
            dv,
            de,
            drho,
            dh,
            mu_max,
            visc,
            visc_j,
            dt,
            xsph,
            dalpha,
        } = *self;
        dv.pack(out);
        for x in [de, drho, dh, mu_max, visc] {
            out.push(x.to_bits());
        }
        out.push(visc_j as u64);
        out.push(dt.to_bits());
        xsph.pack(out);
        out.push(dalpha.to_bits());
    }
    fn unpack(w: &[u64]) -> Self {
        let f = |k: usize| f64::from_bits(w[k]);
        Row {
            dv: Exchange::unpack(&w[0..3]),
            de: f(3),
            drho: f(4),
            dh: f(5),
            mu_max: f(6),
            visc: f(7),
            visc_j: w[8] as usize,
            dt: f(9),
            xsph: Exchange::unpack(&w[10..13]),
            dalpha: f(13),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Vec3;

    #[test]
    fn rows_cross_bit_for_bit() {
        let row = Row {
            dv: Vec3::new(1.0, -0.0, f64::MIN_POSITIVE),
            de: f64::NAN,
            drho: 3.5,
            dh: -2.0,
            mu_max: 1e300,
            visc: 0.25,
            visc_j: 123_456_789,
            dt: f64::INFINITY,
            xsph: Vec3::new(7.0, 8.0, 9.0),
            dalpha: -1e-300,
        };
        let mut w = Vec::new();
        row.pack(&mut w);
        assert_eq!(w.len(), Row::WORDS);
        let back = Row::unpack(&w);
        let mut w2 = Vec::new();
        back.pack(&mut w2);
        assert_eq!(w, w2);
        assert_eq!(back.visc_j, row.visc_j);
        assert_eq!(back.dv.y.to_bits(), (-0.0f64).to_bits());
    }
}
