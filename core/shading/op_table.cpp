// The shader VM's operation table: every family's operations, looked up by name when a program
// loads (programs name their operations, so the add-on and the core never share numbering).
#include <map>
#include <vector>

#include "shading/op_families.h"

namespace morpho {
namespace {

struct Table {
  std::vector<const OpDef*> ops;
  std::map<std::string, const OpDef*> by_name;
  Table() {
    for (auto family : {math_ops, color_ops, ramp_ops, texture_ops, geometry_ops, normal_ops, image_ops, bsdf_input_ops}) {
      for (const OpDef* op : family()) {
        ops.push_back(op);
        by_name[op->name] = op;
      }
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

}  // namespace

std::span<const OpDef* const> shader_ops() { return table().ops; }

const OpDef* find_shader_op(const std::string& name) {
  const auto& by_name = table().by_name;
  const auto it = by_name.find(name);
  return it == by_name.end() ? nullptr : it->second;
}

}  // namespace morpho
