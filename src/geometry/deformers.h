// Procedural per-vertex deformers (twist, bend, wave) for animated meshes. Each acts in
// the mesh's object space on its rest positions; parameters may be keyframed (seconds).
// The deformed normal is the rest normal mapped by the inverse transpose of the
// deformer's analytic Jacobian (exact for the deformed smooth surface, no re-averaging
// over faces, so normals stay identical for a vertex however the mesh is tessellated).
#pragma once
#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cstdint>

#include <limits>
#include <string>
#include <vector>

#include "geometry/keyframes.h"
#include "geometry/triangle_mesh.h"

namespace gt::geom {

enum class DeformerType : unsigned char { Twist, Bend, Wave };

// A 3x3 matrix in column-vector convention: y = m * x, m[row][col].
struct Mat3 {
  float m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Imath::V3f operator*(const Imath::V3f& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  Mat3 operator*(const Mat3& b) const;
  // The cofactor matrix (det * inverse transpose): maps normals, up to length.
  Mat3 cofactor() const;
};

// Let h = dot(p - origin, axis) be the height along the axis and hc = clamp(h, lo, hi)
// (range [lo, hi], default unbounded):
//  Twist: rotate p about the axis line through origin by theta = angle * hc
//         (angle: radians per unit length).
//  Bend:  bend the axis line towards `direction` into a circular arc of curvature
//         k = angle (radians per unit length; radius 1/k) over the range, Barr (1984):
//         with x = dot(p - origin, direction) and theta = k hc,
//           h' = sin(theta)/k - x sin(theta) + cos(theta)(h - hc)
//           x' = x cos(theta) + (1 - cos(theta))/k + sin(theta)(h - hc)
//         (the third coordinate is unchanged); beyond the range the ends continue straight.
//  Wave:  p' = p + direction * amplitude * sin(2 pi (hc - speed t) / wavelength + phase).
struct Deformer {
  DeformerType type = DeformerType::Twist;
  Imath::V3f axis{0, 1, 0};       // unit
  Imath::V3f origin{0, 0, 0};
  Imath::V3f direction{1, 0, 0};  // bend/wave: unit, perpendicular to axis (bend) or any (wave)
  float lo = -std::numeric_limits<float>::infinity(), hi = std::numeric_limits<float>::infinity();
  // Keyframed parameters (seconds); an empty track means the constant in `fallback`.
  Track<float> angle, amplitude, wavelength, speed, phase;
  float angleValue = 0.0f, amplitudeValue = 0.0f, wavelengthValue = 1.0f, speedValue = 0.0f, phaseValue = 0.0f;

  // The deformer's parameters at time t.
  struct State {
    float angle, amplitude, wavelength, speed, phase, time;
  };
  State at(float t) const;
  // Deformed position of p and the Jacobian d p' / d p.
  Imath::V3f apply(const State& s, const Imath::V3f& p, Mat3& jacobian) const;
};

// positions = deformers applied in order to `rest` (the inputs); normals (when
// restNormals is not empty) = restNormals mapped by the inverse transposed Jacobian
// chain, normalised. Output vectors are resized to the rest sizes. Parallel (TBB).
void deform(const std::vector<Deformer>& deformers, float time, const std::vector<Imath::V3f>& rest,
            const std::vector<Imath::V3f>& restNormals, std::vector<Imath::V3f>& positions,
            std::vector<Imath::V3f>& normals);

// Linear-blend skinning (glTF 2.0, 3.7.3.3): vertex i's matrix is the weighted sum
// M = sum_k w_k jointMatrices[joints[i * influences + k]] (weights sum to 1; Imath
// row vectors), p' = p M. Normals (when restNormals is not empty) go through the inverse
// transpose of M's 3x3 part (its cofactor over the determinant), tangents (when
// restTangents is not empty) through the 3x3 part itself, both renormalised; a tangent's
// handedness w flips where det < 0 (a mirroring pose). Outputs are resized to the rest
// sizes; they may alias the inputs. Parallel (TBB).
void linearBlendSkin(const std::vector<Imath::M44f>& jointMatrices, int influences,
                     const std::vector<std::uint16_t>& joints, const std::vector<float>& weights,
                     const std::vector<Imath::V3f>& rest, const std::vector<Imath::V3f>& restNormals,
                     const std::vector<Imath::V4f>& restTangents, std::vector<Imath::V3f>& positions,
                     std::vector<Imath::V3f>& normals, std::vector<Imath::V4f>& tangents);

}  // namespace gt::geom
