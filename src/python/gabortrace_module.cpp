// `import gabortrace`: the noise library and the renderer for studies in Python
// (pybind11). Noises are evaluated over numpy arrays of points exactly as the C++ code
// evaluates them (2D, solid, or surface with normals and optional footprints), analytic
// variances and spectra come from the same formulas, and a scene renders to an array.
// Every error of the C++ side (a JSON-pointer message) becomes a ValueError with the
// same text; nothing here lets an exception cross into the interpreter unconverted.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/comparison_noise_json.h"
#include "config/noise_json.h"
#include "config/texture_json.h"
#include "noise/phasor.h"
#include "noise/gabor_noise2d.h"
#include "noise/gabor_noise3d.h"
#include "noise/wavelet_noise.h"
#include "noise/spectrum.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "texture/noise_texture.h"

namespace py = pybind11;
using namespace gt;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A noise spec given as a dict or JSON text: a bare noise spec (Gabor, or
// {"type": "perlin" | "sparse_convolution", ...}), read as `gabortrace noise` reads it,
// or a texture slot ({"noise": spec, "scale", "domain", "filter_width", ...}) read as a
// scene's slot is.
nlohmann::json specJson(const py::object& spec) {
  std::string text;
  if (py::isinstance<py::str>(spec)) text = spec.cast<std::string>();
  else text = py::module_::import("json").attr("dumps")(spec).cast<std::string>();
  return config::parseJsonText(text, "spec");
}

// The points' array checked: (N, d) with d in `dims`.
py::buffer_info points(const Array& a, const char* name, std::initializer_list<py::ssize_t> dims) {
  py::buffer_info b = a.request();
  bool ok = b.ndim == 2;
  if (ok) {
    ok = false;
    for (py::ssize_t d : dims) ok |= b.shape[1] == d;
  }
  if (!ok) throw py::value_error(std::string(name) + " must be an array of shape (N, 2) or (N, 3)");
  return b;
}

class Noise {
 public:
  explicit Noise(const py::object& spec) {
    const nlohmann::json j = specJson(spec);
    if (j.is_object() && j.contains("noise")) {
      desc_ = config::parseTextureSlot(j, "");
    } else if (config::isPerlinSpec(j)) {  // bare specs: as `gabortrace noise` reads them
      desc_.noise.kind = tex::NoiseKind::Perlin;
      desc_.noise.perlin = config::parsePerlinSpec(j);
    } else if (config::isSparseConvolutionSpec(j)) {
      desc_.noise.kind = tex::NoiseKind::SparseConvolution;
      desc_.noise.sparse = config::parseSparseConvolutionSpec(j);
    } else if (config::isWaveletSpec(j)) {
      desc_.noise.kind = tex::NoiseKind::Wavelet;
      desc_.noise.wavelet = config::parseWaveletSpec(j);
    } else {
      desc_.noise.noise = config::parseNoiseSpec(j);  // the noise command's default mode
    }
    // A bare phase spec is evaluated unfiltered (footprints are refused in evaluate).
    if (!gabor::filterable(desc_.noise.noise.output)) desc_.noise.filter = false;
    texture_ = std::make_unique<tex::NoiseTexture>(desc_.noise);
    if (desc_.noise.kind == tex::NoiseKind::Gabor) {
      gabor2_ = std::make_unique<gabor::GaborNoise2D>(desc_.noise.noise);
      gabor3_ = std::make_unique<gabor::GaborNoise3D>(desc_.noise.noise);
    } else if (desc_.noise.kind == tex::NoiseKind::Perlin) {
      perlin_ = std::make_unique<gabor::PerlinNoise>(desc_.noise.perlin);
    } else if (desc_.noise.kind == tex::NoiseKind::SparseConvolution) {
      sparse_ = std::make_unique<gabor::SparseConvolutionNoise>(desc_.noise.sparse);
    } else {
      wavelet_ = std::make_unique<gabor::WaveletNoise>(desc_.noise.wavelet);
    }
  }

  // Values (N,) or, with gradient, (values, gradients (N, d)). 2D points: the 2D noise;
  // 3D without normals: the solid noise; 3D with normals: the noise on the surface
  // (setup-free surface noise, or the solid noise's tangent-plane slice with
  // "domain": "solid"), filtered (Eq. 20-23) when footprints dpdx, dpdy are given.
  py::object evaluate(const Array& pts, const py::object& normals, const py::object& dpdx, const py::object& dpdy,
                      bool gradient) const {
    const py::buffer_info b = points(pts, "points", {2, 3});
    const py::ssize_t n = b.shape[0], d = b.shape[1];
    const double* p = static_cast<const double*>(b.ptr);
    py::array_t<float> values(n);
    py::array_t<float> grads(std::vector<py::ssize_t>{n, d});
    float* v = values.mutable_data();
    float* g = grads.mutable_data();
    const gabor::NoiseOutput output = desc_.noise.noise.output;
    const gabor::PhasorProfile profile = desc_.noise.noise.profile;
    const bool phasor = output != gabor::NoiseOutput::Value;
    if (phasor && gradient)
      throw py::value_error(std::string("gradient is computed for the value output only, not \"") +
                            gabor::toString(output) + "\"");
    if (!gabor::filterable(output) && !dpdx.is_none()) throw py::value_error(gabor::phaseFilterRefusal());
    if (d == 2) {
      if (!normals.is_none() || !dpdx.is_none() || !dpdy.is_none())
        throw py::value_error("normals and footprints need 3D points (N, 3)");
      py::gil_scoped_release release;
      if (gabor2_) {  // the batch path `gabortrace noise` takes for its rows
        std::vector<float> xs(n), ys(n);
        for (py::ssize_t i = 0; i < n; ++i) xs[i] = float(p[2 * i]), ys[i] = float(p[2 * i + 1]);
        if (phasor) {
          std::vector<gabor::Phasor> z(n);
          gabor2_->evaluatePhasor(xs.data(), ys.data(), z.data(), std::size_t(n));
          for (py::ssize_t i = 0; i < n; ++i) v[i] = gabor::outputOf(z[i], output, profile);
        } else if (!gradient) {
          gabor2_->evaluate(xs.data(), ys.data(), v, std::size_t(n));
        } else {
          std::vector<gabor::ValueGrad2> r(n);
          gabor2_->evaluateGrad(xs.data(), ys.data(), r.data(), std::size_t(n));
          for (py::ssize_t i = 0; i < n; ++i) v[i] = r[i].value, g[2 * i] = r[i].dx, g[2 * i + 1] = r[i].dy;
        }
      }
      if (!gabor2_) withComparison([&](const auto& noise) {
        for (py::ssize_t i = 0; i < n; ++i) {
          const float x = float(p[2 * i]), y = float(p[2 * i + 1]);
          float gx = 0, gy = 0;
          v[i] = gradient ? noise.evaluateGrad(x, y, gx, gy) : noise.evaluate(x, y);
          g[2 * i] = gx, g[2 * i + 1] = gy;
        }
      });
    } else if (normals.is_none()) {
      if (!dpdx.is_none() || !dpdy.is_none()) throw py::value_error("footprints need normals (the tangent plane)");
      py::gil_scoped_release release;
      auto solid = [&](const auto& noise) {
        for (py::ssize_t i = 0; i < n; ++i) {
          const gabor::Vec3 q{float(p[3 * i]), float(p[3 * i + 1]), float(p[3 * i + 2])};
          gabor::Vec3 grad;
          v[i] = noise.evaluateGrad(q, grad);
          g[3 * i] = grad.x, g[3 * i + 1] = grad.y, g[3 * i + 2] = grad.z;
        }
      };
      if (gabor3_ && phasor) {
        for (py::ssize_t i = 0; i < n; ++i)
          v[i] = gabor::outputOf(gabor3_->evaluatePhasor({float(p[3 * i]), float(p[3 * i + 1]), float(p[3 * i + 2])}),
                                 output, profile);
      } else if (gabor3_) {
        solid(*gabor3_);
      } else {
        withComparison(solid);
      }
    } else {
      const Array na = normals.cast<Array>();
      const py::buffer_info nb = points(na, "normals", {3});
      if (nb.shape[0] != n) throw py::value_error("normals must have one row per point");
      const double* nn = static_cast<const double*>(nb.ptr);
      const double *fx = nullptr, *fy = nullptr;
      Array ax, ay;
      if (dpdx.is_none() != dpdy.is_none()) throw py::value_error("give both dpdx and dpdy, or neither");
      if (!dpdx.is_none()) {
        ax = dpdx.cast<Array>();
        ay = dpdy.cast<Array>();
        const py::buffer_info bx = points(ax, "dpdx", {3}), by = points(ay, "dpdy", {3});
        if (bx.shape[0] != n || by.shape[0] != n) throw py::value_error("dpdx and dpdy must have one row per point");
        fx = static_cast<const double*>(bx.ptr);
        fy = static_cast<const double*>(by.ptr);
      }
      tex::NoiseTextureDesc desc = desc_.noise;
      desc.filter = fx != nullptr;
      const tex::NoiseTexture& texture = desc.filter == desc_.noise.filter ? *texture_ : *(unfiltered());
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < n; ++i) {
        tex::ShadingPoint sp;
        sp.p = {float(p[3 * i]), float(p[3 * i + 1]), float(p[3 * i + 2])};
        sp.n = gabor::normalize(gabor::Vec3{float(nn[3 * i]), float(nn[3 * i + 1]), float(nn[3 * i + 2])});
        if (fx) {
          sp.dpdx = {float(fx[3 * i]), float(fx[3 * i + 1]), float(fx[3 * i + 2])};
          sp.dpdy = {float(fy[3 * i]), float(fy[3 * i + 1]), float(fy[3 * i + 2])};
        }
        sp.pObject = sp.pRest = sp.p;
        sp.nObject = sp.nRest = sp.n;
        sp.dpdxObject = sp.dpdxRest = sp.dpdx;
        sp.dpdyObject = sp.dpdyRest = sp.dpdy;
        if (phasor) {
          v[i] = texture.output(sp);
          continue;
        }
        const tex::NoiseSample s = texture.sample(sp, false, gradient);
        v[i] = s.value;
        g[3 * i] = s.gradient.x, g[3 * i + 1] = s.gradient.y, g[3 * i + 2] = s.gradient.z;
      }
    }
    if (gradient) return py::make_tuple(values, grads);
    return std::move(values);
  }

  // The analytic variance of what evaluate returns for `where`: "2d" (Eq. 9 with the
  // 2D kernel's energy), "solid" (the 3D kernel's) or "surface" (points with normals,
  // unfiltered). The comparison noises are normalised to 1.
  double variance(const std::string& where) const {
    if (where == "2d") return gabor2_ ? gabor2_->variance() : 1.0;
    if (where == "solid") return gabor3_ ? gabor3_->variance() : 1.0;
    if (where == "surface") return texture_->variance();
    throw py::value_error("variance: where must be \"2d\", \"solid\" or \"surface\", got '" + where + "'");
  }

  // The analytic power spectrum of the 2D Gabor noise (Eq. 10 per layer) at (fx, fy).
  py::array_t<double> spectrum(const Array& fx, const Array& fy) const {
    if (desc_.noise.kind != tex::NoiseKind::Gabor)
      throw py::value_error("spectrum: only Gabor noises have the paper's analytic spectrum here");
    const py::buffer_info bx = fx.request(), by = fy.request();
    if (bx.size != by.size) throw py::value_error("fx and fy must have the same size");
    gabor::AnalyticSpectrum s(desc_.noise.noise, true);
    py::array_t<double> out(bx.shape);
    const double *x = static_cast<const double*>(bx.ptr), *y = static_cast<const double*>(by.ptr);
    double* o = out.mutable_data();
    for (py::ssize_t i = 0; i < bx.size; ++i) o[i] = s(x[i], y[i]);
    return out;
  }

  std::string spec() const {
    if (desc_.noise.kind == tex::NoiseKind::Gabor) return config::toJson(desc_.noise.noise).dump();
    return "";
  }

 private:
  // Calls f with whichever comparison noise this is (Perlin, sparse convolution,
  // wavelet): they share the evaluate / evaluateGrad interface.
  template <class F>
  void withComparison(F&& f) const {
    if (perlin_) f(*perlin_);
    else if (sparse_) f(*sparse_);
    else if (wavelet_) f(*wavelet_);
  }
  const tex::NoiseTexture* unfiltered() const {
    if (!unfiltered_) {
      tex::NoiseTextureDesc d = desc_.noise;
      d.filter = !desc_.noise.filter;
      unfiltered_ = std::make_unique<tex::NoiseTexture>(d);
    }
    return unfiltered_.get();
  }
  tex::ProceduralTextureDesc desc_;
  std::unique_ptr<tex::NoiseTexture> texture_;
  mutable std::unique_ptr<tex::NoiseTexture> unfiltered_;
  std::unique_ptr<gabor::GaborNoise2D> gabor2_;
  std::unique_ptr<gabor::GaborNoise3D> gabor3_;
  std::unique_ptr<gabor::PerlinNoise> perlin_;
  std::unique_ptr<gabor::SparseConvolutionNoise> sparse_;
  std::unique_ptr<gabor::WaveletNoise> wavelet_;
};

// Renders a scene file to (H, W, C) float32 with the channel names of the EXR.
py::tuple renderScene(const std::string& path, py::object spp, py::object width, py::object height, py::object seed,
                      int threads) {
  std::vector<std::string> warnings;
  scene::Scene s = scene::loadScene(path, &warnings);
  render::RenderOptions o = render::optionsFromScene(s);
  o.progress = false;
  o.threads = threads;
  if (!spp.is_none()) o.spp = spp.cast<int>();
  if (!width.is_none()) o.width = width.cast<int>();
  if (!height.is_none()) o.height = height.cast<int>();
  if (!seed.is_none()) o.seed = seed.cast<uint32_t>();
  for (int v : {o.spp, o.width, o.height})
    if (v <= 0 || v > 1 << 16) throw py::value_error("spp, width and height must be in 1 ... 65536");
  render::RenderResult r;
  {
    py::gil_scoped_release release;
    r = render::render(s, o);
  }
  py::array_t<float> img(std::vector<py::ssize_t>{r.image.height, r.image.width, r.image.channels});
  std::copy(r.image.pixels.begin(), r.image.pixels.end(), img.mutable_data());
  return py::make_tuple(img, r.image.channelNames, warnings);
}

}  // namespace

PYBIND11_MODULE(gabortrace, m) {
  m.doc() = "gabortrace: Gabor noise (Lagae et al. 2009) and its renderer, for studies";
  // C++ errors keep their message; std::exception subclasses that are not input errors
  // (bad_alloc) become MemoryError through pybind11's default translation.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {  // ConfigError, ParamError, SceneError...
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<Noise>(m, "Noise", "A noise from a spec: a bare noise spec or a texture slot (dict or JSON text)")
      .def(py::init<const py::object&>(), py::arg("spec"))
      .def("evaluate", &Noise::evaluate, py::arg("points"), py::arg("normals") = py::none(),
           py::arg("dpdx") = py::none(), py::arg("dpdy") = py::none(), py::arg("gradient") = false,
           "Values at points (N,2) or (N,3); with normals on the surface; with dpdx, dpdy filtered; "
           "gradient=True also returns the gradients")
      .def("variance", &Noise::variance, py::arg("where") = "2d",
           "The analytic variance of the values for 2D points (\"2d\", Eq. 9), 3D points (\"solid\") or "
           "points with normals (\"surface\")")
      .def("spectrum", &Noise::spectrum, py::arg("fx"), py::arg("fy"), "The analytic 2D power spectrum")
      .def_property_readonly("spec", &Noise::spec, "The canonical JSON spec of a Gabor noise");
  m.def("render", &renderScene, py::arg("scene"), py::arg("spp") = py::none(), py::arg("width") = py::none(),
        py::arg("height") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = 0,
        "Renders a scene file: returns (image (H, W, C) float32, channel names, warnings)");
}
