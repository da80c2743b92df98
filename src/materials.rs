//! The material table of §3.2: 24 built-in materials, changed with
//! `set_material NAME ... end_material` and extended with `add_material`.
//! Values and their sources: docs/materials.md.

/// Declares the material constants once: the struct, the name table used by
/// the deck parser, and get/set by name.
macro_rules! material_fields {
    ($( $name:ident, $unit:literal, $doc:literal; )*) => {
        /// Constants of one material, cgs unless noted.
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct Material {
            /// Name as used after `material` in a deck (e.g. `al6061`).
            pub name: String,
            /// Number of §3.2 (1-based; added materials follow the built-ins).
            pub number: usize,
            /// One-line description.
            pub description: String,
            $( #[doc = $doc] pub $name: f64, )*
        }

        /// (name, unit, description) of every material constant, in §3.2 order.
        pub const MATERIAL_FIELDS: &[(&str, &str, &str)] = &[ $( (stringify!($name), $unit, $doc), )* ];

        impl Material {
            pub fn get(&self, field: &str) -> Option<f64> {
                match field { $( stringify!($name) => Some(self.$name), )* _ => None }
            }
            /// Returns false if `field` is not a material constant.
            pub fn set(&mut self, field: &str, value: f64) -> bool {
                match field { $( stringify!($name) => { self.$name = value; true } )* _ => false }
            }
        }
    };
}

material_fields! {
    rho_0, "g/cc", "Solid density";
    cs_0, "cm/s", "Solid sound speed";
    cv_0, "erg/g/K", "Solid specific heat";
    a_mol, "amu", "Molecular atomic weight";
    a_atm, "amu", "Atomic weight";
    z_atm, "", "Atomic charge (number)";
    ion_en, "eV", "First ionization energy";
    gamma_G, "", "Grueneisen gamma";
    gamma_1, "", "Grueneisen density factor";
    s_shock, "", "Us-Up slope s";
    gamma_mol, "", "Molecular gamma for the ideal-gas law";
    cv_liq, "erg/g/K", "Liquid specific heat";
    tmelt, "K", "Melt temperature";
    hmelt, "erg/g", "Heat of fusion";
    tvap, "K", "Vaporization temperature";
    hvap, "erg/g", "Heat of vaporization";
    tdiss, "K", "Dissociation temperature";
    hdiss, "erg/g", "Dissociation energy";
    dbar, "", "Wondy/PUFF constant dbar";
    sbar, "", "Wondy/PUFF constant sbar";
    thmcon, "erg/cm/K/s", "Thermal conductivity";
    ey, "dyn/cm^2", "Young's modulus";
    sy, "dyn/cm^2", "Yield strength";
    st, "dyn/cm^2", "Tensile strength";
    sf, "dyn/cm^2", "Fracture strength";
    pr, "", "Poisson's ratio (0 to 0.5)";
    em, "", "Maximum extension at fracture";
    br, "", "Brittleness index (0 to 1)";
}

/// The most materials `add_material` may add in one run (§3.2).
pub const MAX_ADDED: usize = 25;

/// The run's material table: built-ins first, then added ones.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialTable {
    pub materials: Vec<Material>,
    pub n_builtin: usize,
}

impl MaterialTable {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.materials.iter().position(|m| m.name == name)
    }
    pub fn get(&self, i: usize) -> &Material {
        &self.materials[i]
    }
}
