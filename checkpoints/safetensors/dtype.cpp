// Element types of the safetensors format: names as the format spells them, sizes.
#include <string>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"

namespace mg {
namespace {

struct DTypeInfo {
  DType type;
  const char* name;
  size_t size;
};

constexpr DTypeInfo kDTypes[] = {
    {DType::BOOL, "BOOL", 1}, {DType::U8, "U8", 1},     {DType::I8, "I8", 1},
    {DType::I16, "I16", 2},   {DType::U16, "U16", 2},   {DType::F16, "F16", 2},
    {DType::BF16, "BF16", 2}, {DType::I32, "I32", 4},   {DType::U32, "U32", 4},
    {DType::F32, "F32", 4},   {DType::F64, "F64", 8},   {DType::I64, "I64", 8},
    {DType::U64, "U64", 8},
};

const DTypeInfo& info(DType t) {
  for (const DTypeInfo& d : kDTypes)
    if (d.type == t) return d;
  throw internal_error("unknown DType value " + std::to_string(int(t)));
}

}  // namespace

const char* dtype_name(DType t) { return info(t).name; }
size_t dtype_size(DType t) { return info(t).size; }

DType parse_dtype(const std::string& name) {
  for (const DTypeInfo& d : kDTypes)
    if (name == d.name) return d.type;
  std::string known;
  for (const DTypeInfo& d : kDTypes) known += std::string(known.empty() ? "" : ", ") + d.name;
  throw bad_input("unsupported dtype \"" + name + "\"").hint("supported: " + known);
}

int64_t TensorView::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;  // validated at parse time: no overflow
  return n;
}

}  // namespace mg
