"""The Python module (src/python): numpy results against the C++ CLI for the same spec,
against the analytic results, and bad input as ValueError with the CLI's message.
Run by ctest (tests/python/CMakeLists.txt) with PYTHONPATH at the built module and
GABORTRACE_BIN at the gabortrace binary."""
import json
import os
import subprocess

import numpy as np
import OpenImageIO as oiio
import pytest

import gabortrace

BIN = os.environ["GABORTRACE_BIN"]
SRC = os.environ["GABORTRACE_SOURCE_DIR"]

ANISO = {"seed": 7, "layers": [{"type": "anisotropic", "a": 0.05, "F0": 0.0625, "omega0": 0.6,
                                 "impulses": 30, "K": 1.0}]}


def read_exr(path):
    buf = oiio.ImageBuf(path)
    return buf.get_pixels(oiio.FLOAT)


def test_2d_values_equal_the_cli_image(tmp_path):
    # `gabortrace noise` samples pixel (i, j) at origin + (i + 0.5, j + 0.5) * scale; the
    # module evaluates the same points through the same batch path. Float summation
    # order is the only difference allowed: 1e-5 of the noise's standard deviation.
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(ANISO))
    out = tmp_path / "noise.exr"
    subprocess.run([BIN, "noise", "--spec", str(spec), "--size", "48x32", "--scale", "2",
                    "--origin", "10,-5", "-o", str(out), "--quiet"], check=True)
    img = read_exr(str(out))[..., 0]
    j, i = np.mgrid[0:32, 0:48]
    pts = np.stack([10 + (i + 0.5) * 2, -5 + (j + 0.5) * 2], axis=-1).reshape(-1, 2)
    noise = gabortrace.Noise(ANISO)
    values = noise.evaluate(pts).reshape(32, 48)
    sigma = np.sqrt(noise.variance("2d"))
    assert np.max(np.abs(values - img)) <= 1e-5 * sigma


def test_gradients_match_finite_differences():
    # Windowed kernels (a truncated one jumps by up to the cutoff, 5 % of K, where an
    # impulse leaves the radius, which no derivative sees). Central differences with
    # step h = 1e-3: truncation error ~ (2 pi F0 h)^2 / 6 ~ 1e-7 of the gradient, float
    # rounding ~ 1e-7 sigma / h = 1e-4 sigma per unit; 2 % of sigma 2 pi F0 covers both.
    rng = np.random.default_rng(1)
    windowed = dict(ANISO, window=True, mode="fast")  # the window is a fast-mode option
    for spec, dim in [(windowed, 2), (windowed, 3), ({"type": "perlin", "frequency": 0.1, "octaves": 3}, 3),
                      ({"type": "wavelet", "frequency": 0.1, "bands": 2}, 2)]:
        noise = gabortrace.Noise(spec)
        where = "2d" if dim == 2 else "solid"
        pts = rng.uniform(-200, 200, size=(200, dim))
        v, g = noise.evaluate(pts, gradient=True)
        assert g.shape == (200, dim)
        h = 1e-3
        for k in range(dim):
            e = np.zeros(dim)
            e[k] = h
            fd = (noise.evaluate(pts + e) - noise.evaluate(pts - e)) / (2 * h)
            scale = np.sqrt(noise.variance(where)) * 2 * np.pi * 0.1
            assert np.max(np.abs(fd - g[:, k])) < 2e-2 * scale, (spec, k)


def test_variance_matches_the_analytic_one():
    # Points 200 units apart (beyond the kernel radius, so independent); N = 4000 gives
    # the sample variance a relative standard error of sqrt((kurtosis - 1) / N), about
    # 0.03 for a near-Gaussian noise: 5 of those bound a false failure.
    noise = gabortrace.Noise(ANISO)
    i = np.arange(4000)
    pts = np.stack([(i % 64) * 200.0, (i // 64) * 200.0], axis=-1)
    v = noise.evaluate(pts)
    assert abs(v.var() / noise.variance("2d") - 1) < 5 * 0.03


def test_surface_noise_filtering_removes_variance_with_the_footprint():
    # Points on a plane with normal z: the unfiltered surface noise has the analytic
    # variance; footprints of a few wavelengths (Eq. 20-23) remove most of it.
    noise = gabortrace.Noise({"noise": ANISO, "domain": "surface"})
    rng = np.random.default_rng(2)
    pts = np.column_stack([rng.uniform(0, 5000, 3000), rng.uniform(0, 5000, 3000), np.zeros(3000)])
    normals = np.tile([0.0, 0.0, 1.0], (3000, 1))
    var = []
    for width in [0.0, 4.0, 32.0]:
        if width == 0.0:
            v = noise.evaluate(pts, normals=normals)
        else:
            dpdx = np.tile([width, 0.0, 0.0], (3000, 1))
            dpdy = np.tile([0.0, width, 0.0], (3000, 1))
            v = noise.evaluate(pts, normals=normals, dpdx=dpdx, dpdy=dpdy)
        var.append(v.var())
    assert var[0] > var[1] > var[2]
    assert var[2] < 0.2 * var[0]


def test_spectrum_peaks_at_the_kernel_frequency():
    # An anisotropic kernel's spectrum (Eq. 10) peaks at +-F0 (cos omega0, sin omega0).
    noise = gabortrace.Noise(ANISO)
    f0, w0 = 0.0625, 0.6
    peak = noise.spectrum(np.array([f0 * np.cos(w0)]), np.array([f0 * np.sin(w0)]))[0]
    away = noise.spectrum(np.array([-f0 * np.sin(w0)]), np.array([f0 * np.cos(w0)]))[0]
    assert peak > 0 and away < 1e-3 * peak
    assert json.loads(noise.spec)["layers"][0]["F0"] == pytest.approx(f0)


def test_render_equals_the_cli_render(tmp_path):
    # Renders are deterministic: the module's image is the CLI's EXR, bit for bit.
    scene = os.path.join(SRC, "scenes", "granite.json")
    img, names, warnings = gabortrace.render(scene, spp=2, width=40, height=30, seed=3)
    assert img.shape == (30, 40, len(names)) and names[:3] == ["R", "G", "B"]
    out = tmp_path / "r.exr"
    subprocess.run([BIN, "render", scene, "--spp", "2", "--res", "40x30", "--seed", "3", "-o", str(out),
                    "--quiet"], check=True)
    cli = read_exr(str(out))
    assert np.array_equal(img[..., :3], cli[..., :3])


def test_bad_input_is_a_value_error_with_the_cli_message(tmp_path):
    bad = {"layers": [{"type": "isotropic", "a": -1, "F0": 0.1, "impulses": 10}]}
    with pytest.raises(ValueError) as err:
        gabortrace.Noise(bad)
    assert "/layers/0/a" in str(err.value)
    spec = tmp_path / "bad.json"
    spec.write_text(json.dumps(bad))
    cli = subprocess.run([BIN, "noise", "--spec", str(spec), "-o", str(tmp_path / "x.exr")],
                         capture_output=True, text=True)
    assert cli.returncode != 0
    assert str(err.value) in cli.stderr
    for spec_text, part in [("{not json", "spec"), ('{"type": "perlin", "lacunarity": 1}', "/lacunarity"),
                            ('{"type": "perlin", "octaves": -2}', "/octaves")]:
        with pytest.raises(ValueError, match=part):
            gabortrace.Noise(spec_text)
    noise = gabortrace.Noise(ANISO)
    with pytest.raises(ValueError):
        noise.evaluate(np.zeros((5, 4)))
    with pytest.raises(ValueError):
        noise.evaluate(np.zeros((5, 3)), normals=np.zeros((4, 3)))
    with pytest.raises(ValueError):
        noise.evaluate(np.zeros((5, 2)), normals=np.zeros((5, 3)))
    with pytest.raises(ValueError, match="missing.json"):
        gabortrace.render(str(tmp_path / "missing.json"))
    with pytest.raises(ValueError):
        gabortrace.render(os.path.join(SRC, "scenes", "granite.json"), spp=0)


def test_phasor_outputs_equal_the_cli_images(tmp_path):
    # The phase and a phasor profile over 2D points are the CLI's `--signal` images: both
    # take the same batch path (GaborNoise2D::evaluatePhasor). The phase is an angle in
    # (-pi, pi], so the tolerance (float summation order, 1e-5 sigma on each part) is
    # stated in radians where |z| is not tiny; near z = 0 the angle is ill-conditioned.
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(ANISO))
    j, i = np.mgrid[0:32, 0:48]
    pts = np.stack([10 + (i + 0.5) * 2, -5 + (j + 0.5) * 2], axis=-1).reshape(-1, 2)
    sigma = np.sqrt(gabortrace.Noise(ANISO).variance("2d"))
    intensity = gabortrace.Noise(dict(ANISO, output="intensity")).evaluate(pts).reshape(32, 48)
    for output, profile in [("phase", None), ("phasor", "square"), ("intensity", None)]:
        args = ["--signal", output] + (["--profile", profile] if profile else [])
        out = tmp_path / f"{output}.exr"
        subprocess.run([BIN, "noise", "--spec", str(spec), "--size", "48x32", "--scale", "2",
                        "--origin", "10,-5", "-o", str(out), "--quiet"] + args, check=True)
        img = read_exr(str(out))[..., 0]
        spec_json = dict(ANISO, output=output, **({"profile": profile} if profile else {}))
        values = gabortrace.Noise(spec_json).evaluate(pts).reshape(32, 48)
        strong = intensity > 0.05 * sigma  # the angle is well defined there
        if output == "phase":
            diff = np.angle(np.exp(1j * (values - img)))  # wrapped difference
            assert np.all(np.abs(values) <= np.pi + 1e-6)
            assert np.max(np.abs(diff[strong])) <= 1e-5 / 0.05
        elif output == "phasor":  # a square wave: +-1, equal away from its jumps
            assert set(np.unique(values)) <= {-1.0, 0.0, 1.0}
            assert np.mean(values[strong] == img[strong]) > 0.999
        else:
            assert np.max(np.abs(values - img)) <= 1e-5 * sigma
            assert np.all(values >= 0)


def test_phasor_outputs_refuse_what_is_not_defined():
    # Gradients exist for the value only; the phase cannot be filtered (a wrapped angle has
    # no footprint average): both are ValueErrors naming why, never a crash.
    pts = np.zeros((4, 3))
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    with pytest.raises(ValueError, match="value output only"):
        gabortrace.Noise(dict(ANISO, output="phasor")).evaluate(np.zeros((4, 2)), gradient=True)
    phase = gabortrace.Noise({"noise": dict(ANISO, output="phase"), "domain": "surface", "filter": False})
    with pytest.raises(ValueError, match="phase"):
        phase.evaluate(pts, normals=normals, dpdx=np.ones((4, 3)), dpdy=np.ones((4, 3)))
    with pytest.raises(ValueError, match="/profile"):
        gabortrace.Noise(dict(ANISO, output="value", profile="saw"))
    # A filtered intensity on a surface is defined and averages the intensity's variation
    # away: at 40 units per pixel (footprint sigma 20 units, about the kernel radius) its
    # variance measured 0.10 of the unfiltered one over 5 seeds (0.098-0.103); unfiltered
    # it would be 1, so the bound 0.5 only fails if the footprint is not used.
    inten = gabortrace.Noise({"noise": dict(ANISO, output="intensity"), "domain": "surface"})
    rng = np.random.default_rng(5)
    p = np.column_stack([rng.uniform(0, 3000, 2000), rng.uniform(0, 3000, 2000), np.zeros(2000)])
    n = np.tile([0.0, 0.0, 1.0], (2000, 1))
    raw = inten.evaluate(p, normals=n)
    wide = inten.evaluate(p, normals=n, dpdx=np.tile([40.0, 0, 0], (2000, 1)), dpdy=np.tile([0, 40.0, 0], (2000, 1)))
    assert np.all(np.isfinite(wide)) and wide.var() < 0.5 * raw.var()
