// A compiled shader node tree: a flat program of operations on a stack of float slots, as
// Cycles' SVM runs it (intern/cycles/kernel/svm/svm.h): one operation per node, each reading its
// inputs from slots and writing its outputs to slots that every consumer shares. The add-on
// compiles Blender's node trees into this form (python_addon/morpho/export/shader_compiler.py);
// the format is documented in docs/ARCHITECTURE.md ("Shader programs").
//
// Loading validates every argument (slot ranges, constants, images, attributes) and folds
// operations whose inputs are all constant and which do not read the shading point: they run
// once, here, with the very code that would run per hit, and their outputs become constants.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/math.h"
#include "shading/shader_globals.h"

namespace morpho {

class Images;
class ShaderProgram;

// One evaluation: the stack, the program (constants, images, attributes), the shading point.
struct EvalState {
  float* stack;
  const ShaderProgram& program;
  const ShaderGlobals& ctx;
  int offset = 0;  // which of ctx.offsets position-reading operations add (bump, texture footprints)

  float f(int32_t slot) const { return stack[slot]; }
  Vec3 v(int32_t slot) const { return {stack[slot], stack[slot + 1], stack[slot + 2]}; }
  void set(int32_t slot, float x) { stack[slot] = x; }
  void set(int32_t slot, Vec3 x) {
    stack[slot] = x.x;
    stack[slot + 1] = x.y;
    stack[slot + 2] = x.z;
  }
  // False for outputs nobody reads (their slot is the scratch area): skip costly work.
  bool used(int32_t slot) const;
  Vec3 position() const { return ctx.p + ctx.offsets[offset]; }
  // Barycentrics at the current offset (attributes seen from the displaced position).
  float bary_u() const { return ctx.u + dot(ctx.offsets[offset], ctx.du_dp); }
  float bary_v() const { return ctx.v + dot(ctx.offsets[offset], ctx.dv_dp); }
};

using OpFn = void (*)(const int32_t* args, EvalState& state);
// An operation's form for one instruction whose constant inputs the loader knows: null keeps the
// general form. `args` are the instruction's arguments after loading (outputs no one reads per
// hit moved to the scratch area), `varying_inputs` bit k: argument k varies per hit, `stack` the
// loaded stack (the constant inputs' values). It may append words to the instruction's arguments
// (`extra`, read by the specialised form after the signature's arguments): values computed here
// from the constant inputs by the general form's own expressions, so the outputs keep their bits.
using OpSpecializer = OpFn (*)(const int32_t* args, uint32_t varying_inputs, const float* stack, std::vector<int32_t>& extra);

// An operation of the shader VM. `signature` has one character per argument:
//   p  integer parameter (a mode or flag)     f / v  float / vector (3 slots) input
//   F / V  float / vector output (-1: unused)  c  offset into the constants, n  their count
//   i  image index                             a  attribute index (into the program's names)
// `modes` names the values of the first p parameter, in order (Blender's enum identifiers), so
// the add-on's encoding can be checked against the core's.
struct OpDef {
  const char* name;
  const char* signature;
  OpFn fn;
  bool reads_context = false;  // depends on the shading point: never folded
  std::span<const char* const> modes = {};
  // For an operation that does not read the shading point: per argument, the bit mask of the
  // argument positions (inputs) that this output depends on (inputs' own entries unused). An
  // output none of whose inputs vary then stays constant although others vary (its value is
  // computed once, at loading): a Principled BSDF with only Base Color linked keeps its
  // roughness, weights and IOR constant, bound once instead of per hit. Empty: every output
  // depends on every input.
  std::span<const uint32_t> output_inputs = {};
  OpSpecializer specialize = nullptr;
};

// Every operation the core knows (shading/op_table.cpp).
std::span<const OpDef* const> shader_ops();
const OpDef* find_shader_op(const std::string& name);

// The plain-data form of a program (the bindings fill it from the add-on's dict).
struct ProgramDesc {
  std::vector<std::string> op_names;        // names used by `code`, indexed by its op words
  std::vector<int32_t> code;                // [op, argc, args...] per instruction
  std::vector<float> stack;                 // initial slot values (constants of unlinked inputs)
  std::vector<float> constants;             // read-only tables (ramps, curves)
  std::vector<std::string> attribute_names; // mesh attributes the program reads
  size_t image_count = 0;                   // images the program reads (indices < image_count)
};

class ShaderProgram {
 public:
  // Validates and folds; throws InputError naming `owner` and the bad instruction.
  ShaderProgram(const ProgramDesc& desc, std::string owner);

  // Runs the program at a shading point. `stack` holds stack_size() floats.
  void evaluate(const ShaderGlobals& ctx, float* stack) const;
  // Whether a stack this program evaluated before may be evaluated again as it is: every slot an
  // evaluation reads is then either constant (never written per hit: its loaded value stays) or
  // written earlier in the same evaluation, by an operation that writes every output it has at
  // every evaluation. Such a stack starts as initial_stack() and skips evaluate()'s copy.
  bool keeps_stack() const { return keeps_stack_; }
  std::span<const float> initial_stack() const { return initial_stack_; }
  // evaluate() on a stack kept from an earlier evaluation of this program (keeps_stack()).
  void evaluate_kept(const ShaderGlobals& ctx, float* stack) const;
  size_t stack_size() const { return initial_stack_.size(); }
  size_t slot_count() const { return slot_count_; }
  size_t instruction_count() const { return instructions_.size(); }
  size_t folded_count() const { return folded_count_; }
  size_t specialized_count() const { return specialized_count_; }  // instructions with OpDef::specialize's form
  // After folding: true when nothing per hit writes the slot (its value is initial_value()).
  bool is_constant(int32_t slot) const { return !varying_[size_t(slot)]; }
  float initial_value(int32_t slot) const { return initial_stack_[size_t(slot)]; }
  Vec3 initial_vector(int32_t slot) const;
  const std::string& owner() const { return owner_; }

  std::span<const float> constants() const { return constants_; }
  const std::vector<std::string>& attribute_names() const { return attribute_names_; }
  // Attribute index -> the scene-wide attribute id (Scene::attribute_id), set when the program
  // is added to a scene.
  void bind_attributes(std::vector<int32_t> ids) { attribute_ids_ = std::move(ids); }
  int32_t attribute_id(int32_t index) const {
    return size_t(index) < attribute_ids_.size() ? attribute_ids_[size_t(index)] : -1;
  }
  size_t image_count() const { return image_count_; }
  // Image index -> the scene's image table entry.
  void bind_images(const Images* table, std::vector<int32_t> ids) {
    image_table_ = table;
    image_ids_ = std::move(ids);
  }
  const Images* image_table() const { return image_table_; }
  // What the program computes, as a hash: its instructions, slots and constants, and the versions
  // of the images it reads (Images::version). Equal hashes: the same values at every point.
  uint64_t content_hash() const;
  int32_t image_id(int32_t index) const { return size_t(index) < image_ids_.size() ? image_ids_[size_t(index)] : -1; }

 private:
  struct Instruction {
    const OpDef* op;
    uint32_t first_arg;
    OpFn fn;  // op->fn, or its form specialised to this instruction's constant inputs (OpDef::specialize)
  };
  void validate_and_fold(const ProgramDesc& desc);
  // `uv_map; set_offset 1; uv_map; set_offset 2; uv_map; set_offset 0` of one map, run from
  // offset 0 (an image's footprint, as the add-on compiles it), becomes one uv_map_footprint.
  void fuse_footprint_uv_maps();
  // Each instruction whose operation has a specialised form for its constant inputs gets it.
  void specialize(const std::vector<uint32_t>& varying_inputs_of);
  bool find_keeps_stack() const;

  std::string owner_;
  std::vector<int32_t> args_;            // every instruction's arguments (unused outputs remapped)
  std::vector<Instruction> instructions_;
  std::vector<float> initial_stack_;     // slots + scratch for unused outputs
  std::vector<bool> varying_;
  std::vector<float> constants_;
  std::vector<std::string> attribute_names_;
  std::vector<int32_t> attribute_ids_;
  std::vector<int32_t> image_ids_;
  const Images* image_table_ = nullptr;
  size_t slot_count_ = 0, image_count_ = 0, folded_count_ = 0, specialized_count_ = 0;
  bool keeps_stack_ = false;
};

inline bool EvalState::used(int32_t slot) const { return size_t(slot) < program.slot_count(); }

}  // namespace morpho
