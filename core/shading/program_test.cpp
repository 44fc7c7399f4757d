// The shader VM: validation of every argument, constant folding with the per-hit code, shared
// slots, evaluation offsets.
#include "shading/program.h"

#include <bit>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "base/error.h"
#include "geometry/mesh.h"
#include "shading/program_builder_test_util.h"

#include <set>
#include <vector>

namespace morpho {
namespace {

TEST(ShaderProgram, EveryOperationHasAValidSignatureAndAUniqueName) {
  std::set<std::string> names;
  for (const OpDef* op : shader_ops()) {
    EXPECT_TRUE(names.insert(op->name).second) << op->name;
    EXPECT_EQ(find_shader_op(op->name), op);
    for (const char* c = op->signature; *c; ++c) EXPECT_NE(std::string("pfvFVcnia").find(*c), std::string::npos) << op->name;
  }
  EXPECT_GE(names.size(), 40u);
}

TEST(ShaderProgram, FoldsConstantOperationsWithTheirOwnCode) {
  TestProgram p;
  const int32_t a = p.constant({2.0f}), b = p.constant({3.0f}), zero = p.constant({0.0f});
  const int32_t sum = p.slot(1), product = p.slot(1);
  p.emit("math", {0, 0, a, b, zero, sum});         // ADD
  p.emit("math", {2, 0, sum, b, zero, product});   // MULTIPLY of a folded result
  const ShaderProgram program = p.build();
  EXPECT_EQ(program.instruction_count(), 0u);
  EXPECT_EQ(program.folded_count(), 2u);
  EXPECT_TRUE(program.is_constant(product));
  EXPECT_FLOAT_EQ(program.initial_value(product), 15.0f);
}

TEST(ShaderProgram, KeepsOperationsThatReadTheShadingPointOrTheirResults) {
  TestProgram p;
  const int32_t position = p.slot(3), length = p.slot(1), zero3 = p.constant({0, 0, 0}), zero = p.constant({0.0f});
  p.emit("geometry", {0, position});  // POSITION: per hit
  p.emit("vector_math", {12, position, zero3, zero3, zero, length, -1});  // LENGTH of it
  const ShaderProgram program = p.build();
  EXPECT_EQ(program.instruction_count(), 2u);
  EXPECT_FALSE(program.is_constant(length));
  ShaderGlobals ctx;
  ctx.p = Vec3(3.0f, 4.0f, 12.0f);
  std::vector<float> stack(program.stack_size());
  program.evaluate(ctx, stack.data());
  EXPECT_FLOAT_EQ(stack[size_t(length)], 13.0f);
}

TEST(ShaderProgram, OutputsOfConstantInputsStayConstantWhenOtherInputsVary) {
  // A Principled BSDF with only Base Color linked: its roughness, weights and IOR do not depend
  // on the base, so they stay constant (bound once, not per hit) with the values the operation
  // gives (those of the same program with every input constant); the colours follow the base.
  enum Arg { kDiffuse = 9, kDiffuseWeight, kF0, kSpecularWeight, kGlassWeight, kGlassColor, kRoughness, kCoat, kIor };
  auto principled = [](bool base_per_hit, bool metallic_per_hit, std::vector<int32_t>& args) {
    TestProgram p;
    const int32_t base = p.slot(3);
    p.desc.stack[size_t(base)] = 0.3f, p.desc.stack[size_t(base) + 1] = 0.6f, p.desc.stack[size_t(base) + 2] = 0.9f;
    if (base_per_hit) p.emit("geometry", {0, base});  // POSITION as the base colour: per hit
    args = {base, p.constant({0.0f}), p.constant({0.8f, 0.8f, 0.8f}), metallic_per_hit ? base + 1 : p.constant({0.25f}),
            p.constant({0.5f}), p.constant({0.0f}), p.constant({1.7f}), p.constant({0.1f}), p.constant({0.4f})};
    for (const int width : {3, 1, 3, 1, 1, 3, 1, 1, 1}) args.push_back(p.slot(width));
    p.emit("principled_v1", {args[0], args[1], args[2], args[3], args[4], args[5], args[6], args[7], args[8], args[9],
                             args[10], args[11], args[12], args[13], args[14], args[15], args[16], args[17]});
    return p.build();
  };
  std::vector<int32_t> args, reference_args, both_args;
  const ShaderProgram program = principled(true, false, args);
  const ShaderProgram reference = principled(false, false, reference_args);  // everything folded
  ASSERT_EQ(args, reference_args);
  EXPECT_EQ(program.instruction_count(), 2u);
  EXPECT_EQ(reference.instruction_count(), 0u);
  for (const int k : {kDiffuse, kF0, kGlassColor}) EXPECT_FALSE(program.is_constant(args[size_t(k)])) << k;
  ShaderGlobals ctx;
  ctx.p = Vec3(0.3f, 0.6f, 0.9f);  // the reference's base
  const std::vector<float> stack = run(program, ctx);
  for (const int k : {kDiffuseWeight, kSpecularWeight, kGlassWeight, kRoughness, kCoat, kIor}) {
    const int32_t slot = args[size_t(k)];
    EXPECT_TRUE(program.is_constant(slot)) << k;
    EXPECT_EQ(program.initial_value(slot), reference.initial_value(slot)) << k;  // exactly the operation's value
    EXPECT_EQ(stack[size_t(slot)], reference.initial_value(slot)) << k;          // what a reader sees per hit
  }
  for (const int k : {kDiffuse, kF0, kGlassColor}) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(stack[size_t(args[size_t(k)] + c)], reference.initial_value(args[size_t(k)] + c)) << k;
  }
  EXPECT_FLOAT_EQ(program.initial_value(args[kRoughness]), 1.0f);
  EXPECT_FLOAT_EQ(program.initial_value(args[kDiffuseWeight]), 0.75f * 0.9f);
  // Metallic per hit as well: everything that reads it varies.
  const ShaderProgram both = principled(true, true, both_args);
  for (const int k : {kDiffuseWeight, kSpecularWeight, kGlassWeight, kF0}) EXPECT_FALSE(both.is_constant(both_args[size_t(k)])) << k;
  for (const int k : {kRoughness, kCoat, kIor}) EXPECT_TRUE(both.is_constant(both_args[size_t(k)])) << k;
}

TEST(ShaderProgram, SharedSlotsFeedEveryConsumer) {
  TestProgram p;
  const int32_t position = p.slot(3), x = p.slot(1), y = p.slot(1), z = p.slot(1), sum = p.slot(1);
  const int32_t zero = p.constant({0.0f});
  p.emit("geometry", {0, position});
  p.emit("separate_xyz", {position, x, y, z});
  p.emit("math", {0, 0, x, x, zero, sum});  // x + x reads one slot twice
  const ShaderProgram program = p.build();
  ShaderGlobals ctx;
  ctx.p = Vec3(0.25f, 1.0f, 2.0f);
  std::vector<float> stack(program.stack_size());
  program.evaluate(ctx, stack.data());
  EXPECT_FLOAT_EQ(stack[size_t(sum)], 0.5f);
  EXPECT_FLOAT_EQ(stack[size_t(z)], 2.0f);
}

TEST(ShaderProgram, OffsetsDisplacePositionReadsUntilReset) {
  TestProgram p;
  const int32_t here = p.slot(3), displaced = p.slot(3), again = p.slot(3);
  p.emit("geometry", {0, here});
  p.emit("set_offset", {1});
  p.emit("geometry", {0, displaced});
  p.emit("set_offset", {0});
  p.emit("geometry", {0, again});
  const ShaderProgram program = p.build();
  ShaderGlobals ctx;
  ctx.p = Vec3(1.0f, 2.0f, 3.0f);
  ctx.ng = Vec3(0.0f, 0.0f, 1.0f);
  ctx.footprint = 0.5f;
  ctx.set_offsets();
  std::vector<float> stack(program.stack_size());
  program.evaluate(ctx, stack.data());
  const Vec3 d = Vec3(stack[size_t(displaced)], stack[size_t(displaced) + 1], stack[size_t(displaced) + 2]) - ctx.p;
  EXPECT_NEAR(length(d), 0.5f, 1e-6f);
  EXPECT_NEAR(dot(d, ctx.ng), 0.0f, 1e-6f);  // in the tangent plane, as Cycles' dP.dx
  EXPECT_FLOAT_EQ(stack[size_t(again)], 1.0f);
}

// An image's footprint as the add-on compiles it (the UV map at the point, at dP.dx and at dP.dy,
// then back to offset 0) loads as one uv_map_footprint that gives the sequence's values bit for
// bit; the same sequence with a do-nothing set_offset inside stays as written (the reference).
TEST(ShaderProgram, TheUvMapAtThreeOffsetsIsFusedIntoOneOperationWithTheSameValues) {
  const std::vector<float> vertices{0, 0, 0, 2, 0, 0, 0, 3, 0};
  const std::vector<uint32_t> triangles{0, 1, 2};
  const std::vector<float> uvs{0.1f, 0.2f, 0.9f, 0.3f, 0.2f, 0.7f};  // per corner, as Blender's
  MeshArrays arrays;
  arrays.vertices = vertices.data();
  arrays.num_vertices = 3;
  arrays.triangles = triangles.data();
  arrays.num_triangles = 1;
  arrays.attributes.push_back({"$uv", 2, uvs.data()});
  TriangleMesh mesh("tri", arrays);
  mesh.bind_attribute_ids({"$uv"});
  auto footprint = [](bool fusable, int32_t& uv0, int32_t& uv1, int32_t& uv2, int32_t& after) {
    TestProgram p;
    p.desc.attribute_names = {"$uv"};
    uv0 = p.slot(3), uv1 = p.slot(3), uv2 = p.slot(3), after = p.slot(3);
    p.emit("uv_map", {0, uv0});
    if (!fusable) p.emit("set_offset", {0});
    p.emit("set_offset", {1});
    p.emit("uv_map", {0, uv1});
    p.emit("set_offset", {2});
    p.emit("uv_map", {0, uv2});
    p.emit("set_offset", {0});
    p.emit("geometry", {0, after});  // the position: at offset 0 again
    ShaderProgram program = p.build();
    program.bind_attributes({0});
    return program;
  };
  int32_t a0, a1, a2, a_after, b0, b1, b2, b_after;
  const ShaderProgram fused = footprint(true, a0, a1, a2, a_after);
  const ShaderProgram reference = footprint(false, b0, b1, b2, b_after);
  EXPECT_EQ(fused.instruction_count(), 2u);
  EXPECT_EQ(reference.instruction_count(), 8u);
  for (const float u : {0.0f, 0.1f, 0.37f, 0.6f}) {
    for (const float v : {0.0f, 0.25f, 0.4f}) {
      ShaderGlobals ctx;
      ctx.mesh = &mesh;
      ctx.p = Vec3(2.0f * u, 3.0f * v, 0.0f);
      ctx.u = u, ctx.v = v;
      ctx.du_dp = Vec3(0.5f, 0.0f, 0.0f), ctx.dv_dp = Vec3(0.0f, 1.0f / 3.0f, 0.0f);
      ctx.ng = Vec3(0.0f, 0.0f, 1.0f);
      ctx.footprint = 0.05f;
      ctx.set_offsets();
      std::vector<float> a(fused.stack_size()), b(reference.stack_size());
      fused.evaluate(ctx, a.data());
      reference.evaluate(ctx, b.data());
      for (const auto& [x, y] : {std::pair{a0, b0}, {a1, b1}, {a2, b2}, {a_after, b_after}}) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(a[size_t(x + c)], b[size_t(y + c)]) << u << " " << v << " slot " << x;
      }
      // The offsets' values are the map's at the displaced barycentrics (not the point's again).
      const float w = 1.0f - u - v;
      EXPECT_NEAR(a[size_t(a0)], w * 0.1f + u * 0.9f + v * 0.2f, 1e-6f);
      EXPECT_GT(std::abs(a[size_t(a1)] - a[size_t(a0)]) + std::abs(a[size_t(a1) + 1] - a[size_t(a0) + 1]), 1e-3f);
      EXPECT_GT(std::abs(a[size_t(a2)] - a[size_t(a0)]) + std::abs(a[size_t(a2) + 1] - a[size_t(a0) + 1]), 1e-3f);
      EXPECT_EQ(a[size_t(a_after)], ctx.p.x);
    }
  }
}

TEST(ShaderProgram, RejectsMalformedProgramsNamingTheProblem) {
  auto fails = [](TestProgram p, const std::string& expected) {
    try {
      (void)p.build();
      ADD_FAILURE() << "no error, expected " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  TestProgram unknown;
  unknown.emit("no_such_op", {});
  fails(unknown, "unknown operation 'no_such_op'");
  TestProgram argc;
  argc.emit("math", {0, 0, 0});
  fails(argc, "has 3 arguments; it takes 6");
  TestProgram range;
  const int32_t out = range.slot(1);
  range.emit("math", {0, 0, 99, 0, 0, out});
  fails(range, "input slot 99 is out of range");
  TestProgram vector_tail;
  const int32_t one = vector_tail.slot(1);
  vector_tail.emit("geometry", {0, one});  // a vector output in a one-slot stack
  fails(vector_tail, "output slot 0 is out of range");
  TestProgram image;
  const int32_t v = image.slot(3), f = image.slot(1);
  image.emit("image_texture", {0, 0, 0, 0, 0, f, v, v, v, v, f});
  fails(image, "image 0 does not exist");
  TestProgram table;
  const int32_t t = table.slot(4);
  table.emit("color_ramp", {1, t, 0, 8, t, t});
  fails(table, "constants out of range");
  TestProgram nan;
  nan.desc.stack = {std::nanf("")};
  fails(nan, "non-finite");
  TestProgram truncated;
  truncated.desc.op_names = {"math"};
  truncated.desc.code = {0, 6, 1};
  fails(truncated, "truncated");
}

TEST(ShaderProgram, UnusedOutputsGoToScratch) {
  TestProgram p;
  const int32_t v = p.constant({0.2f, 0.4f, 0.6f}), fac = p.slot(1);
  p.emit("separate_color", {0, v, -1, fac, -1});
  const ShaderProgram program = p.build();
  EXPECT_FLOAT_EQ(program.initial_value(fac), 0.4f);
}

// A Principled BSDF with only Base Color varying runs as a form specialised to its constant inputs
// (op_principled_v1_base: the constants' clamps computed once, at loading): each output it writes
// per hit must be the general operation's value bit for bit, for constants in and out of their
// ranges and base colours with negative, zero, huge, subnormal, infinite and NaN components.
TEST(ShaderProgram, APrincipledWithOnlyBaseColorVaryingKeepsTheGeneralOperationsBits) {
  const OpDef* general = find_shader_op("principled_v1");
  ASSERT_NE(general, nullptr);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  const std::vector<float> bases = {0.3f, 0.0f, -0.0f, -0.7f, 1.0f, 4.5f, 1e30f, 1e-40f, 0.05f, inf, -inf, nan};
  struct Constants {
    float subsurface;
    Vec3 subsurface_color;
    float metallic, specular, specular_tint;
  };
  const Constants sets[] = {{0.0f, Vec3(0.8f), 0.0f, 0.5f, 0.0f},
                            {0.3f, Vec3(0.2f, -0.5f, 1.5f), 0.4f, 0.2f, 0.7f},
                            {1.5f, Vec3(2.0f, 0.0f, 0.1f), 1.0f, 20.0f, 1.0f},
                            {-0.2f, Vec3(0.5f), 2.0f, -1.0f, -0.5f},
                            {0.5f, Vec3(0.1f, 0.2f, 0.3f), 0.25f, 12.5f, 0.3f}};
  size_t compared = 0;
  for (const Constants& c : sets) {
    TestProgram p;
    const int32_t base = p.slot(3);
    p.emit("geometry", {0, base});  // POSITION as the base colour: per hit
    std::vector<int32_t> args = {base,
                                 p.constant({c.subsurface}),
                                 p.constant({c.subsurface_color.x, c.subsurface_color.y, c.subsurface_color.z}),
                                 p.constant({c.metallic}),
                                 p.constant({c.specular}),
                                 p.constant({c.specular_tint}),
                                 p.constant({0.5f}),
                                 p.constant({0.1f}),
                                 p.constant({0.2f})};
    for (const int width : {3, 1, 3, 1, 1, 3, 1, 1, 1}) args.push_back(p.slot(width));
    p.emit("principled_v1", {args[0], args[1], args[2], args[3], args[4], args[5], args[6], args[7], args[8], args[9],
                             args[10], args[11], args[12], args[13], args[14], args[15], args[16], args[17]});
    const ShaderProgram program = p.build();
    ASSERT_EQ(program.specialized_count(), 1u);
    for (size_t i = 0; i < bases.size(); ++i) {
      for (size_t j = 0; j < bases.size(); ++j) {
        ShaderGlobals ctx;
        ctx.p = Vec3(bases[i], bases[j], bases[(i + j + 5) % bases.size()]);
        const std::vector<float> got = run(program, ctx);
        // The general operation on the stack this hit starts from, with the base the geometry
        // operation wrote (the position plus offset 0: -0 reads +0).
        std::vector<float> want(program.initial_stack().begin(), program.initial_stack().end());
        for (int w = 0; w < 3; ++w) want[size_t(base + w)] = got[size_t(base + w)];
        EvalState state{want.data(), program, ctx};
        general->fn(args.data(), state);
        for (const int k : {9, 11, 14}) {  // diffuse colour, specular F0, glass colour: what varies
          for (int w = 0; w < 3; ++w) {
            const size_t slot = size_t(args[size_t(k)] + w);
            EXPECT_EQ(std::bit_cast<uint32_t>(got[slot]), std::bit_cast<uint32_t>(want[slot]))
                << "output " << k << "." << w << " at base (" << ctx.p.x << ", " << ctx.p.y << ", " << ctx.p.z << ")";
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 5u * 12u * 12u * 9u);
  // Another input varying as well: the general form.
  TestProgram both;
  const int32_t base = both.slot(3), metallic = both.slot(1);
  both.emit("geometry", {0, base});
  both.emit("separate_xyz", {base, metallic, -1, -1});
  std::vector<int32_t> args = {base, both.constant({0.0f}), both.constant({0.8f, 0.8f, 0.8f}), metallic, both.constant({0.5f}),
                               both.constant({0.0f}), both.constant({0.5f}), both.constant({0.0f}), both.constant({0.0f})};
  for (const int width : {3, 1, 3, 1, 1, 3, 1, 1, 1}) args.push_back(both.slot(width));
  both.emit("principled_v1", {args[0], args[1], args[2], args[3], args[4], args[5], args[6], args[7], args[8], args[9],
                              args[10], args[11], args[12], args[13], args[14], args[15], args[16], args[17]});
  EXPECT_EQ(both.build().specialized_count(), 0u);
}

// A program whose every operation writes all its outputs at every evaluation keeps its stack from
// hit to hit (ShaderProgram::keeps_stack: no copy of the loaded stack per hit): a run of
// evaluations on one kept stack must give each hit a fresh copy's values, bit for bit. A program
// with an instruction that reads a slot a later one writes (a fresh copy gives it the loaded
// value) does not keep it.
TEST(ShaderProgram, AKeptStackGivesEveryHitAFreshCopysValues) {
  TestProgram p;
  const int32_t position = p.slot(3), x = p.slot(1), y = p.slot(1), z = p.slot(1), sum = p.slot(1), mixed = p.slot(3);
  const int32_t half = p.constant({0.5f}), colour = p.constant({0.2f, 0.4f, 0.8f});
  p.emit("geometry", {0, position});
  p.emit("separate_xyz", {position, x, y, z});
  p.emit("math", {0, 0, x, y, half, sum});
  p.emit("mix_color", {0, 1, 0, sum, colour, position, mixed});
  const ShaderProgram program = p.build();
  ASSERT_TRUE(program.keeps_stack());
  std::vector<float> kept(program.initial_stack().begin(), program.initial_stack().end());
  const float points[][3] = {{0.1f, 0.2f, 0.3f}, {-4.0f, 0.5f, 1e20f}, {0.0f, 0.0f, 0.0f}, {0.7f, -0.7f, 2.0f}, {1e-3f, 9.0f, -1.0f}};
  for (const auto& q : points) {
    ShaderGlobals ctx;
    ctx.p = Vec3(q[0], q[1], q[2]);
    program.evaluate_kept(ctx, kept.data());
    const std::vector<float> fresh = run(program, ctx);
    for (size_t slot = 0; slot < program.slot_count(); ++slot) {
      EXPECT_EQ(std::bit_cast<uint32_t>(kept[slot]), std::bit_cast<uint32_t>(fresh[slot])) << "slot " << slot;
    }
  }
  EXPECT_FLOAT_EQ(kept[size_t(sum)], 1e-3f + 9.0f);

  TestProgram late;
  const int32_t pos = late.slot(3), read_first = late.constant({0.25f}), out = late.slot(1), zero = late.constant({0.0f});
  late.emit("geometry", {0, pos});
  late.emit("math", {0, 0, pos, read_first, zero, out});  // pos.x + the loaded 0.25
  late.emit("separate_xyz", {pos, read_first, -1, -1});    // then the slot holds pos.x
  const ShaderProgram late_program = late.build();
  EXPECT_FALSE(late_program.keeps_stack());
  ShaderGlobals ctx;
  ctx.p = Vec3(2.0f, 0.0f, 0.0f);
  EXPECT_FLOAT_EQ(run(late_program, ctx)[size_t(out)], 2.25f);
  // An operation not known to write every output (here a noise texture) keeps the copy too.
  TestProgram unknown;
  const int32_t co = unknown.slot(3), fac = unknown.slot(1), noise_colour = unknown.slot(3);
  const int32_t scale = unknown.constant({5.0f}), detail = unknown.constant({2.0f}), rough = unknown.constant({0.5f}),
                distortion = unknown.constant({0.0f}), w = unknown.constant({0.0f});
  unknown.emit("geometry", {0, co});
  unknown.emit("noise_texture", {3, co, w, scale, detail, rough, distortion, fac, noise_colour});
  EXPECT_FALSE(unknown.build().keeps_stack());
}

}  // namespace
}  // namespace morpho
