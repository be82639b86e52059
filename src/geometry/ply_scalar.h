// PLY scalar types (classic and sized names), their sizes and binary decoding, shared by
// the mesh pre-scan and the point-cloud reader.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace gt::geom::detail {

enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64, Invalid };

inline PlyType plyType(const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::I8;
  if (t == "uchar" || t == "uint8") return PlyType::U8;
  if (t == "short" || t == "int16") return PlyType::I16;
  if (t == "ushort" || t == "uint16") return PlyType::U16;
  if (t == "int" || t == "int32") return PlyType::I32;
  if (t == "uint" || t == "uint32") return PlyType::U32;
  if (t == "float" || t == "float32") return PlyType::F32;
  if (t == "double" || t == "float64") return PlyType::F64;
  return PlyType::Invalid;
}

// Bytes of one value in binary PLY; 0 for Invalid.
inline std::size_t plyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
    default: return 0;
  }
}

// One binary value at p (plyTypeSize(type) bytes, in the file's byte order) as a double.
inline double readPlyScalar(const unsigned char* p, PlyType type, bool bigEndian) {
  unsigned char b[8];
  const std::size_t n = plyTypeSize(type);
  for (std::size_t i = 0; i < n; ++i) b[i] = bigEndian ? p[n - 1 - i] : p[i];
  auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return double(v);
  };
  switch (type) {
    case PlyType::I8: return as(int8_t());
    case PlyType::U8: return as(uint8_t());
    case PlyType::I16: return as(int16_t());
    case PlyType::U16: return as(uint16_t());
    case PlyType::I32: return as(int32_t());
    case PlyType::U32: return as(uint32_t());
    case PlyType::F32: return as(float());
    case PlyType::F64: return as(double());
    default: return 0.0;
  }
}

}  // namespace gt::geom::detail
