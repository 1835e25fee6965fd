//! Mitsuba's named indices of refraction (`<string name="int_ior" value="bk7"/>`), for the
//! dielectric plugins.
//!
//! The table is Mitsuba 3.9.1's `ior_data` (include/mitsuba/render/ior.h, values from Hecht,
//! *Optics*, 4th ed., measured at 0–20 °C and ~589 nm); names are matched case-insensitively, as
//! Mitsuba lower-cases them.

/// (name, index of refraction) per named medium: real, > 0, the same in every RGB channel.
pub const IORS: [(&str, f32); 23] = [
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The index of refraction Mitsuba gives the medium `name` (any case), if it is in the table.
pub fn ior(name: &str) -> Option<f32> {
    let lower = name.to_lowercase();
    IORS.iter().find(|(n, _)| *n == lower).map(|&(_, v)| v)
}

/// Every known name, comma-separated, for messages.
pub fn ior_names() -> String {
    IORS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_in_any_case() {
        assert_eq!(ior("bk7"), Some(1.5046));
        assert_eq!(ior("BK7"), Some(1.5046));
        assert_eq!(ior("Water Ice"), Some(1.31));
        assert_eq!(ior("glass"), None);
        assert!(IORS.iter().all(|&(_, v)| v.is_finite() && v >= 1.0));
        assert!(ior_names().contains("diamond"));
    }
}
