// Builds shader programs by hand for the tests beside the operations (the add-on's compiler
// builds them in Python).
#pragma once

#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "shading/program.h"

namespace morpho {

struct TestProgram {
  ProgramDesc desc;
  std::map<std::string, int32_t> ops;

  int32_t slot(int width) {
    const int32_t s = int32_t(desc.stack.size());
    desc.stack.resize(desc.stack.size() + size_t(width), 0.0f);
    return s;
  }
  int32_t constant(std::initializer_list<float> values) {
    const int32_t s = int32_t(desc.stack.size());
    for (const float v : values) desc.stack.push_back(v);  // not insert(): GCC 12 -Wstringop-overflow false positive
    return s;
  }
  int32_t table(std::initializer_list<float> values) {
    const int32_t offset = int32_t(desc.constants.size());
    desc.constants.insert(desc.constants.end(), values);
    return offset;
  }
  void emit(const std::string& op, std::initializer_list<int32_t> args) {
    if (!ops.count(op)) {
      ops[op] = int32_t(desc.op_names.size());
      desc.op_names.push_back(op);
    }
    desc.code.push_back(ops[op]);
    desc.code.push_back(int32_t(args.size()));
    desc.code.insert(desc.code.end(), args);
  }
  ShaderProgram build() const { return ShaderProgram(desc, "test"); }
};

// Runs a program once at a context and returns its stack.
inline std::vector<float> run(const ShaderProgram& program, const ShaderGlobals& ctx = {}) {
  std::vector<float> stack(program.stack_size());
  program.evaluate(ctx, stack.data());
  return stack;
}

}  // namespace morpho
