"""Mitsuba 3's own values of its plastic and roughplastic BSDFs, f(wo, wi)·cos(theta_i), at a
few direction pairs, into plastic_values.tsv (read by tests/tests/plastic.rs).

    venv/bin/python tests/scenes/mitsuba-xml/references/plastic_values.py

scalar_rgb variant, Mitsuba 3.9.1. Directions are (theta, phi) in degrees in the local frame:
wo towards the viewer (Mitsuba's si.wi), wi towards the light (Mitsuba's wo).
"""

import math
import pathlib

import mitsuba as mi

mi.set_variant("scalar_rgb")

HERE = pathlib.Path(__file__).resolve().parent

# kind, distribution, alpha, diffuse_reflectance, int_ior, ext_ior, nonlinear
CONFIGS = [
    ("plastic", "-", 0.0, [0.5, 0.5, 0.5], 1.49, 1.000277, False),
    ("plastic", "-", 0.0, [0.8, 0.3, 0.2], 1.9, 1.000277, True),
    ("plastic", "-", 0.0, [0.1, 0.27, 0.36], 2.419, 1.333, False),
    ("roughplastic", "beckmann", 0.1, [0.5, 0.5, 0.5], 1.49, 1.000277, False),
    ("roughplastic", "ggx", 0.3, [0.2, 0.4, 0.7], 1.575, 1.000277, False),
    ("roughplastic", "beckmann", 0.05, [0.8, 0.3, 0.2], 1.9, 1.333, True),
    ("roughplastic", "ggx", 1.0, [0.5, 0.5, 0.5], 2.419, 1.000277, False),
    ("roughplastic", "beckmann", 0.6, [0.9, 0.9, 0.9], 1.49, 1.000277, False),
    ("roughplastic", "ggx", 0.02, [0.5, 0.5, 0.5], 1.33, 1.0, True),
]
PAIRS = [((0, 0), (30, 180)), ((30, 0), (30, 180)), ((60, 0), (60, 180)), ((45, 0), (10, 90)),
         ((80, 10), (70, 200)), ((85, 0), (85, 180)), ((20, 0), (75, 45)), ((89, 0), (5, 0)),
         ((10, 0), (12, 180)), ((50, 30), (48, 212))]


def direction(theta, phi):
    t, p = math.radians(theta), math.radians(phi)
    return mi.Vector3f(math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t))


ctx = mi.BSDFContext()
with open(HERE / "plastic_values.tsv", "w") as out:
    out.write("kind\tdistribution\talpha\trho_r\trho_g\trho_b\tint_ior\text_ior\tnonlinear\t"
              "theta_o\tphi_o\ttheta_i\tphi_i\tf_cos_r\tf_cos_g\tf_cos_b\n")
    for kind, dist, alpha, rho, int_ior, ext_ior, nonlinear in CONFIGS:
        cfg = {"type": kind, "diffuse_reflectance": {"type": "rgb", "value": rho},
               "int_ior": int_ior, "ext_ior": ext_ior, "nonlinear": nonlinear}
        if kind == "roughplastic":
            cfg.update(distribution=dist, alpha=alpha)
        bsdf = mi.load_dict(cfg)
        for (to, po), (ti, pi) in PAIRS:
            si = mi.SurfaceInteraction3f()
            si.wi = direction(to, po)
            value = bsdf.eval(ctx, si, direction(ti, pi))
            row = [kind, dist, alpha, *rho, int_ior, ext_ior, int(nonlinear), to, po, ti, pi,
                   *[float(v) for v in value]]
            out.write("\t".join(str(x) for x in row) + "\n")
print("plastic_values.tsv")
