#include "shading/program.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/content_hash.h"
#include "base/error.h"
#include "shading/images.h"

namespace morpho {
namespace {

constexpr size_t kScratchSlots = 4;  // where unused outputs go
constexpr size_t kMaxSlots = 1u << 20;

int width_of(char kind) { return (kind == 'v' || kind == 'V') ? 3 : 1; }

}  // namespace

void make_orthonormals(Vec3 n, Vec3& a, Vec3& b) {
  if (n.x != n.y || n.x != n.z) a = Vec3(n.z - n.y, n.x - n.z, n.y - n.x);  // (1, 1, 1) x N
  else a = Vec3(n.z - n.y, n.x + n.z, -n.y - n.x);                          // (-1, 1, 1) x N
  a = normalize(a);
  b = cross(n, a);
}

void ShaderGlobals::set_offsets() {
  Vec3 a, b;
  make_orthonormals(ng, a, b);
  offsets[0] = Vec3();
  offsets[1] = a * footprint;
  offsets[2] = b * footprint;
}

ShaderProgram::ShaderProgram(const ProgramDesc& desc, std::string owner) : owner_(std::move(owner)) {
  validate_and_fold(desc);
}

uint64_t ShaderProgram::content_hash() const {
  ContentHash h;
  h.add(instructions_.size());
  for (const Instruction& instruction : instructions_) h.add(std::string_view(instruction.op->name)).add(instruction.first_arg);
  h.add(std::span<const int32_t>(args_)).add(std::span<const float>(initial_stack_)).add(std::span<const float>(constants_));
  h.add(slot_count_).add(image_ids_.size());
  for (const int32_t id : image_ids_) h.add(image_table_ != nullptr ? image_table_->version(id) : std::string("unbound"));
  return h.value();
}

Vec3 ShaderProgram::initial_vector(int32_t slot) const {
  return {initial_stack_[size_t(slot)], initial_stack_[size_t(slot) + 1], initial_stack_[size_t(slot) + 2]};
}

void ShaderProgram::validate_and_fold(const ProgramDesc& desc) {
  auto fail = [&](const std::string& message) { throw InputError(owner_ + ": shader program: " + message); };
  if (desc.stack.size() > kMaxSlots) fail("too many stack slots (" + std::to_string(desc.stack.size()) + ")");
  for (float v : desc.stack) {
    if (!std::isfinite(v)) fail("the initial stack holds a non-finite value");
  }
  for (float v : desc.constants) {
    if (!std::isfinite(v)) fail("the constants hold a non-finite value");
  }
  std::vector<const OpDef*> ops;
  for (const std::string& name : desc.op_names) {
    const OpDef* op = find_shader_op(name);
    if (op == nullptr) fail("unknown operation '" + name + "'");
    ops.push_back(op);
  }

  slot_count_ = desc.stack.size();
  image_count_ = desc.image_count;
  constants_ = desc.constants;
  attribute_names_ = desc.attribute_names;
  initial_stack_ = desc.stack;
  initial_stack_.resize(slot_count_ + kScratchSlots, 0.0f);
  varying_.assign(initial_stack_.size(), false);
  for (size_t s = slot_count_; s < varying_.size(); ++s) varying_[s] = true;
  const int32_t scratch = int32_t(slot_count_);

  // A context for folding: pure operations never read it.
  ShaderGlobals no_context;
  EvalState fold_state{initial_stack_.data(), *this, no_context};

  std::vector<uint32_t> varying_inputs_of;  // per kept instruction (OpDef::specialize)
  size_t pc = 0;
  size_t index = 0;
  while (pc < desc.code.size()) {
    const std::string where = "instruction " + std::to_string(index);
    if (pc + 2 > desc.code.size()) fail(where + " is truncated");
    const int32_t op_index = desc.code[pc], argc = desc.code[pc + 1];
    if (op_index < 0 || size_t(op_index) >= ops.size()) fail(where + " uses operation " + std::to_string(op_index) + " of " + std::to_string(ops.size()));
    const OpDef& op = *ops[size_t(op_index)];
    const std::string sig = op.signature;
    if (argc != int32_t(sig.size())) {
      fail(where + " (" + op.name + ") has " + std::to_string(argc) + " arguments; it takes " + std::to_string(sig.size()));
    }
    if (pc + 2 + size_t(argc) > desc.code.size()) fail(where + " (" + op.name + ") is truncated");
    const uint32_t first = uint32_t(args_.size());
    bool inputs_constant = !op.reads_context;
    uint32_t varying_inputs = 0;  // bit k: argument k is an input that varies per hit
    if (!op.output_inputs.empty() && (op.reads_context || op.output_inputs.size() != sig.size() || sig.size() > 32)) {
      fail(std::string("operation '") + op.name + "' has a bad output dependence table");
    }
    for (size_t k = 0; k < sig.size(); ++k) {
      int32_t a = desc.code[pc + 2 + k];
      const char kind = sig[k];
      const std::string what = where + " (" + op.name + ") argument " + std::to_string(k);
      switch (kind) {
        case 'f':
        case 'v':
          if (a < 0 || size_t(a) + size_t(width_of(kind)) > slot_count_) fail(what + ": input slot " + std::to_string(a) + " is out of range");
          for (int w = 0; w < width_of(kind); ++w) {
            if (varying_[size_t(a) + size_t(w)]) inputs_constant = false, varying_inputs |= 1u << k;
          }
          break;
        case 'F':
        case 'V':
          if (a == -1) a = scratch;
          else if (a < 0 || size_t(a) + size_t(width_of(kind)) > slot_count_) fail(what + ": output slot " + std::to_string(a) + " is out of range");
          break;
        case 'c': {
          if (k + 1 >= sig.size() || sig[k + 1] != 'n') fail(what + ": constants without a count");
          const int32_t count = desc.code[pc + 2 + k + 1];
          if (a < 0 || count < 1 || size_t(a) + size_t(count) > constants_.size()) fail(what + ": constants out of range");
          break;
        }
        case 'n':
          break;
        case 'i':
          if (a < 0 || size_t(a) >= image_count_) fail(what + ": image " + std::to_string(a) + " does not exist");
          inputs_constant = false, varying_inputs |= 1u << k;
          break;
        case 'a':
          if (a < 0 || size_t(a) >= attribute_names_.size()) fail(what + ": attribute " + std::to_string(a) + " does not exist");
          inputs_constant = false, varying_inputs |= 1u << k;
          break;
        case 'p':
          break;
        default:
          fail(std::string("operation '") + op.name + "' has a bad signature");
      }
      args_.push_back(a);
    }
    if (inputs_constant) {
      // Folded: run it now on the initial stack; its outputs stay constant.
      op.fn(args_.data() + first, fold_state);
      args_.resize(first);
      ++folded_count_;
    } else {
      instructions_.push_back({&op, first, op.fn});
      // Outputs of constant inputs only: their values now (the per-hit run writes the same ones;
      // the varying outputs' values here are overwritten per hit before anything reads them).
      const bool partly_constant = !op.output_inputs.empty();
      if (partly_constant) op.fn(args_.data() + first, fold_state);
      for (size_t k = 0; k < sig.size(); ++k) {
        if (sig[k] != 'F' && sig[k] != 'V') continue;
        if (partly_constant && (op.output_inputs[k] & varying_inputs) == 0) {
          // Its slot keeps that value (nothing writes it per hit): the per-hit run writes this
          // output to the scratch area instead, where the operation may skip it (EvalState::used).
          args_[first + k] = scratch;
          continue;
        }
        const int32_t a = args_[first + k];
        for (int w = 0; w < width_of(sig[k]); ++w) varying_[size_t(a) + size_t(w)] = true;
      }
      varying_inputs_of.push_back(varying_inputs);
    }
    pc += 2 + size_t(argc);
    ++index;
  }
  for (float& v : initial_stack_) {
    if (!std::isfinite(v)) v = 0.0f;  // a folded operation may overflow; NaN must not reach a pixel
  }
  specialize(varying_inputs_of);
  fuse_footprint_uv_maps();
  keeps_stack_ = find_keeps_stack();
}

bool ShaderProgram::find_keeps_stack() const {
  // Operations read to write every output slot of theirs at every evaluation, whatever the
  // inputs (an output no one reads is the scratch area, which nothing reads): a slot one of them
  // writes is overwritten before anything later reads it, so the last evaluation's value there
  // is never seen. An operation not listed keeps evaluate()'s copy.
  static constexpr const char* kWritesEveryOutput[] = {
      "uv_map", "uv_map_footprint", "texture_coordinate", "object_coordinate", "set_offset", "image_texture",
      "environment_texture", "normal_map", "principled_v1", "math", "vector_math", "clamp", "map_range",
      "map_range_vector", "mapping", "float_from_color", "float_from_vector", "vector_from_float", "copy_vector",
      "geometry", "mix_color", "mix_float", "mix_vector", "mix_vector_non_uniform", "invert", "hue_saturation",
      "bright_contrast", "gamma", "separate_color", "combine_color", "separate_xyz", "combine_xyz"};
  std::vector<bool> written(slot_count_, false);  // by an earlier instruction of the evaluation
  for (const Instruction& ins : instructions_) {
    const bool listed = std::any_of(std::begin(kWritesEveryOutput), std::end(kWritesEveryOutput),
                                    [&](const char* name) { return std::strcmp(name, ins.op->name) == 0; });
    if (!listed) return false;
    const std::string_view sig = ins.op->signature;
    for (size_t k = 0; k < sig.size(); ++k) {
      if (sig[k] != 'f' && sig[k] != 'v') continue;
      // An input a later (or this) instruction writes: a fresh copy gives its loaded value here,
      // a kept stack the last evaluation's.
      const int32_t a = args_[ins.first_arg + k];
      for (int w = 0; w < width_of(sig[k]); ++w) {
        if (varying_[size_t(a) + size_t(w)] && !written[size_t(a) + size_t(w)]) return false;
      }
    }
    for (size_t k = 0; k < sig.size(); ++k) {
      if (sig[k] != 'F' && sig[k] != 'V') continue;
      const int32_t a = args_[ins.first_arg + k];
      if (size_t(a) >= slot_count_) continue;  // the scratch area
      for (int w = 0; w < width_of(sig[k]); ++w) written[size_t(a) + size_t(w)] = true;
    }
  }
  return true;
}

void ShaderProgram::specialize(const std::vector<uint32_t>& varying_inputs_of) {
  // After the last change to the loaded stack: a constant input's value here is the one every
  // hit reads (each evaluation starts from this stack, and a slot that varies is written only by
  // an instruction, after the ones that read its loaded value).
  for (size_t i = 0; i < instructions_.size(); ++i) {
    Instruction& ins = instructions_[i];
    if (ins.op->specialize == nullptr) continue;
    std::vector<int32_t> extra;
    const OpFn fn = ins.op->specialize(args_.data() + ins.first_arg, varying_inputs_of[i], initial_stack_.data(), extra);
    if (fn == nullptr) continue;
    // The specialised form reads its words right after the signature's arguments.
    const uint32_t first = uint32_t(args_.size());
    const size_t argc = std::strlen(ins.op->signature);
    for (size_t k = 0; k < argc; ++k) args_.push_back(args_[ins.first_arg + k]);
    args_.insert(args_.end(), extra.begin(), extra.end());
    ins.first_arg = first;
    ins.fn = fn;
    ++specialized_count_;
  }
}

void ShaderProgram::fuse_footprint_uv_maps() {
  // Six dispatches and three attribute look-ups per image lookup become one of each (the textured
  // room's floor: 10 instructions per hit -> 5). The program is straight-line code, so the
  // offset each instruction runs at is known here.
  static const OpDef* const uv = find_shader_op("uv_map");
  static const OpDef* const set_offset = find_shader_op("set_offset");
  static const OpDef* const fused = find_shader_op("uv_map_footprint");
  const size_t n = instructions_.size();
  auto is = [&](size_t i, const OpDef* op) { return i < n && instructions_[i].op == op; };
  auto arg = [&](size_t i, int k) { return args_[instructions_[i].first_arg + uint32_t(k)]; };
  std::vector<Instruction> out;
  out.reserve(n);
  int offset = 0;
  for (size_t i = 0; i < n;) {
    if (offset == 0 && is(i, uv) && is(i + 1, set_offset) && arg(i + 1, 0) == 1 && is(i + 2, uv) && arg(i + 2, 0) == arg(i, 0) &&
        is(i + 3, set_offset) && arg(i + 3, 0) == 2 && is(i + 4, uv) && arg(i + 4, 0) == arg(i, 0) && is(i + 5, set_offset) &&
        arg(i + 5, 0) == 0) {
      const uint32_t first = uint32_t(args_.size());
      const int32_t fused_args[4] = {arg(i, 0), arg(i, 1), arg(i + 2, 1), arg(i + 4, 1)};
      args_.insert(args_.end(), fused_args, fused_args + 4);
      out.push_back({fused, first, fused->fn});
      i += 6;
      continue;
    }
    if (instructions_[i].op == set_offset) offset = std::clamp(arg(i, 0), 0, 2);
    out.push_back(instructions_[i]);
    ++i;
  }
  instructions_ = std::move(out);
}

void ShaderProgram::evaluate(const ShaderGlobals& ctx, float* stack) const {
  std::memcpy(stack, initial_stack_.data(), initial_stack_.size() * sizeof(float));
  evaluate_kept(ctx, stack);
}

void ShaderProgram::evaluate_kept(const ShaderGlobals& ctx, float* stack) const {
  EvalState state{stack, *this, ctx};
  for (const Instruction& ins : instructions_) ins.fn(args_.data() + ins.first_arg, state);
}

}  // namespace morpho
