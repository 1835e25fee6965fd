//! Mitsuba's named indices of refraction (`<string name="int_ior" value="bk7"/>`).
//!
//! The table is Mitsuba 3's (include/mitsuba/render/ior.h, after Hecht, Optics, 4th ed.:
//! measurements at 0–20 °C near 589 nm). Names are matched case-insensitively, as Mitsuba does.

/// (name, index of refraction) per named dielectric.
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

/// The index of refraction called `name` (any case).
pub fn ior(name: &str) -> Option<f32> {
    let lower = name.to_lowercase();
    IORS.iter().find(|(n, _)| *n == lower).map(|&(_, v)| v)
}

/// Every name, for messages.
pub fn ior_names() -> String {
    IORS.map(|(n, _)| n).join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_found_in_any_case() {
        assert_eq!(ior("polypropylene"), Some(1.49));
        assert_eq!(ior("BK7"), Some(1.5046));
        assert_eq!(ior("Air"), Some(1.000277));
        assert_eq!(ior("unobtainium"), None);
        assert!(ior_names().contains("diamond"));
    }
}
