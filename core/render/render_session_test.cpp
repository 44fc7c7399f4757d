// The progressive session: it converges to exactly what render() renders, shows an edit in the
// next picture, keeps the frame on view changes, recovers from a failed start and stops on time.
#include "render/render_session.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "base/error.h"
#include "render/scene_test_util.h"

namespace morpho {
namespace {

using test::lambert;
using test::Quad;
using test::translated;

using namespace std::chrono_literals;

CameraDesc camera_looking_down(int width, int height) {
  CameraDesc c;
  c.projection = Projection::Perspective;
  c.world_from_camera.m[2][3] = 4.0f;
  c.resolution_x = width;
  c.resolution_y = height;
  c.clip_end = 100.0f;
  return c;
}

// A lit plane under a straight-down sun of irradiance 2: a Lambertian pixel is albedo * 2 / pi.
struct LitPlane {
  Quad quad{3.0f};
  Scene scene;
  uint32_t material = 0, instance = 0;
  explicit LitPlane(int width = 48, int height = 32, float albedo = 0.5f) {
    material = scene.add_material(lambert(albedo));
    instance = scene.add_instance({scene.add_mesh("plane", quad.arrays()), Transform{}, {int32_t(material)}, 1});
    LightDesc sun;
    sun.type = LightType::Sun;
    sun.energy = 2.0f;
    scene.add_light(sun);
    scene.set_world({Rgb(0.0f), 1.0f});
    scene.set_camera(camera_looking_down(width, height));
  }
};

SessionSettings session_settings(int samples, int start_resolution = 8) {
  SessionSettings s;
  s.render.samples = samples;
  s.render.rows_bottom_up = true;
  s.start_resolution = start_resolution;
  return s;
}

// Polls until `done` holds (or fails the test after a generous deadline: a loaded machine).
template <class Predicate>
bool wait_for(Predicate done, std::chrono::seconds deadline = 60s) {
  const auto start = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::steady_clock::now() - start > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

float centre_red(const SessionPicture& p) {
  return (*p.rgba)[(size_t(p.height / 2) * p.width + p.width / 2) * 4];
}

TEST(RenderSession, StartDividerIsCyclesStartPixels) {
  EXPECT_EQ(start_resolution_divider(1280, 720, 64, 1), 16);  // 80 x 45 pixels
  EXPECT_EQ(start_resolution_divider(1280, 720, 64, 2), 16);
  EXPECT_EQ(start_resolution_divider(1280, 720, 0, 2), 2);
  EXPECT_EQ(start_resolution_divider(64, 64, 64, 1), 1);
  EXPECT_EQ(start_resolution_divider(7680, 4320, 64, 1), 128);
}

TEST(RenderSession, ConvergesToExactlyWhatRenderRenders) {
  LitPlane plane;
  RenderSession session(plane.scene, session_settings(6));
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture) && picture.complete; }));
  const SessionStatus status = session.status();
  EXPECT_EQ(status.state, SessionState::Complete);
  EXPECT_EQ(status.frames_built, 1u);
  // 48 x 32 with 8^2 start pixels: dividers 8, 4, 2, then samples at full resolution.
  EXPECT_GE(status.waves, 4u);
  EXPECT_EQ(picture.divider, 1);
  EXPECT_EQ(picture.samples, 6);
  ASSERT_EQ(picture.width, 48);
  ASSERT_EQ(picture.height, 32);
  session.stop();

  RenderSettings settings = session_settings(6).render;
  settings.hybrid_passes = false;
  const RenderResult reference = render(plane.scene, settings);
  ASSERT_EQ(picture.rgba->size(), reference.passes.combined.size());
  for (size_t i = 0; i < picture.rgba->size(); ++i) ASSERT_EQ((*picture.rgba)[i], reference.passes.combined[i]) << i;
  EXPECT_NEAR(centre_red(picture), 0.5f * 2.0f / kPi, 1e-5f);
}

// A ground lit by an emissive quad and a sun (the path integrator samples both from one
// power-proportional table whose sun and world entries depend on the scene's bounds).
struct EmitterScene {
  Quad ground{3.0f}, lamp{0.4f};
  Scene scene;
  uint32_t grey = 0, glow = 0, ground_instance = 0, lamp_instance = 0;
  static Material emitter(float strength, float albedo) {
    Material m = lambert(albedo);
    if (strength > 0.0f) m.elements.push_back(EmissionElement{Tint{Rgb(strength)}});
    return m;
  }
  EmitterScene(Transform lamp_at, float lamp_strength, Transform ground_at, float ground_emission) {
    grey = scene.add_material(emitter(ground_emission, 0.5f));
    glow = scene.add_material(emitter(lamp_strength, 0.0f));
    ground_instance = scene.add_instance({scene.add_mesh("ground", ground.arrays()), ground_at, {int32_t(grey)}, 1});
    lamp_instance = scene.add_instance({scene.add_mesh("lamp", lamp.arrays()), lamp_at, {int32_t(glow)}, 2});
    LightDesc sun;
    sun.type = LightType::Sun;
    sun.energy = 1.0f;
    scene.add_light(sun);
    scene.set_world({Rgb(0.05f), 1.0f});
    scene.set_camera(camera_looking_down(32, 32));
  }
};

// Edits reach what the light sampler precomputes (emissive triangles in world space, their
// powers, the bounds behind the sun's and the world's): after moving the emitter, changing its
// strength, making the ground emit and moving the ground, the session's converged picture is
// exactly a fresh scene's render.
TEST(RenderSession, EditedEmittersLightAsAFreshScene) {
  EmitterScene edited(translated(1.0f, 0.0f, 1.0f), 4.0f, Transform{}, 0.0f);
  RenderSession session(edited.scene, session_settings(4));
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture) && picture.complete; }));
  session.begin_edit();
  edited.scene.set_instance_transform(edited.lamp_instance, translated(-1.0f, 0.5f, 2.0f));
  edited.scene.replace_material(edited.glow, EmitterScene::emitter(9.0f, 0.0f));
  edited.scene.replace_material(edited.grey, EmitterScene::emitter(0.2f, 0.5f));
  edited.scene.set_instance_transform(edited.ground_instance, translated(0.0f, 0.0f, -1.5f));
  const uint64_t version = session.end_edit(kSessionSceneChanged);
  ASSERT_TRUE(wait_for([&] {
    return session.picture(picture.version, picture) && picture.scene_version >= version && picture.complete;
  }));
  session.stop();

  EmitterScene fresh(translated(-1.0f, 0.5f, 2.0f), 9.0f, translated(0.0f, 0.0f, -1.5f), 0.2f);
  RenderSettings settings = session_settings(4).render;
  settings.hybrid_passes = false;
  const RenderResult reference = render(fresh.scene, settings);
  ASSERT_EQ(picture.rgba->size(), reference.passes.combined.size());
  for (size_t i = 0; i < picture.rgba->size(); ++i) ASSERT_EQ((*picture.rgba)[i], reference.passes.combined[i]) << i;
}

double steady_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The timings decompose the time from the change asked for to the picture: they are ordered,
// their parts fit in the whole, and a view change builds no frame.
TEST(RenderSession, PictureTimingsDecomposeTheLatencyOfTheChangeTheyShow) {
  LitPlane plane(64, 64);
  const double before_start = steady_now();
  RenderSession session(plane.scene, session_settings(1 << 20));
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture); }));
  auto check = [&](const SessionPicture& p, double asked_after) {
    const SessionTimings& t = p.timings;
    EXPECT_GE(t.requested_at, asked_after);
    EXPECT_LE(t.requested_at, t.restart_at);
    EXPECT_LE(t.restart_at, p.published_at);
    EXPECT_GE(t.waves, 1);
    EXPECT_GT(t.wave_seconds, 0.0);
    const double parts = t.frame.bvh + t.frame.shading + t.frame.spectral + t.frame.integrator + t.wave_seconds +
                         t.publish_seconds;
    EXPECT_LE(parts, p.published_at - t.restart_at + 1e-6);
    EXPECT_LE(p.seconds, p.published_at - t.restart_at + 1e-6);  // seconds counts from the frame built
  };
  check(picture, before_start);
  EXPECT_TRUE(picture.timings.frame_built);
  EXPECT_GT(picture.timings.frame.bvh, 0.0);  // the first BVH build

  const double before_view = steady_now();
  const uint64_t version = session.set_camera(camera_looking_down(40, 30));
  ASSERT_TRUE(session.wait_picture(version, 60.0, picture));
  check(picture, before_view);
  EXPECT_FALSE(picture.timings.frame_built);
  EXPECT_EQ(picture.timings.frame.integrator, 0.0);
}

TEST(RenderSession, AMaterialEditShowsInTheNextPicture) {
  LitPlane plane;
  RenderSession session(plane.scene, session_settings(1 << 20));  // never completes
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture); }));
  EXPECT_NEAR(centre_red(picture), 0.5f * 2.0f / kPi, 1e-4f);
  session.begin_edit();
  plane.scene.replace_material(plane.material, lambert(0.8f));
  const uint64_t version = session.end_edit(kSessionSceneChanged);
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, picture) && picture.scene_version >= version; }));
  EXPECT_NEAR(centre_red(picture), 0.8f * 2.0f / kPi, 1e-4f);
  EXPECT_EQ(session.status().frames_built, 2u);

  // Moving the plane away leaves the (black) world.
  session.begin_edit();
  plane.scene.set_instance_transform(plane.instance, translated(100.0f, 0.0f, 0.0f));
  const uint64_t moved = session.end_edit(kSessionSceneChanged);
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, picture) && picture.scene_version >= moved; }));
  EXPECT_EQ(centre_red(picture), 0.0f);
  EXPECT_EQ(plane.scene.embree().mesh_builds(), 0u);  // the plane is flattened: the move re-flattened it, no mesh BVH
}

TEST(RenderSession, AViewChangeKeepsTheFrameAndResizesThePicture) {
  LitPlane plane;
  RenderSession session(plane.scene, session_settings(2));
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture) && picture.complete; }));
  session.begin_edit();
  plane.scene.set_camera(camera_looking_down(20, 10));
  const uint64_t version = session.end_edit(kSessionViewChanged);
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, picture) && picture.scene_version >= version && picture.complete; }));
  EXPECT_EQ(picture.width, 20);
  EXPECT_EQ(picture.height, 10);
  EXPECT_EQ(session.status().frames_built, 1u);
  EXPECT_EQ(session.status().restarts, 2u);
}

TEST(RenderSession, SetCameraNeverWaitsForTheWaveAndRefusesABadView) {
  LitPlane plane(256, 256);
  RenderSession session(plane.scene, session_settings(1 << 20));
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture); }));
  CameraDesc bad = camera_looking_down(0, 10);
  EXPECT_THROW(session.set_camera(bad), InputError);
  uint64_t version = 0;
  for (int i = 1; i <= 30; ++i) version = session.set_camera(camera_looking_down(100 + i, 50));  // an orbit's pace
  // wait_picture wakes at the publication (a coarse picture of this plane takes milliseconds),
  // not at its timeout.
  const auto waited_from = std::chrono::steady_clock::now();
  ASSERT_TRUE(session.wait_picture(version, 60.0, picture));
  EXPECT_LT(std::chrono::steady_clock::now() - waited_from, 30s);
  EXPECT_GE(picture.width * picture.divider, 130);  // the last view's picture, maybe coarse
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, picture) && picture.divider == 1; }));
  EXPECT_EQ(picture.width, 130);
  EXPECT_EQ(picture.height, 50);
  EXPECT_EQ(session.status().frames_built, 1u);
}

TEST(RenderSession, TheRenderBorderLeavesTheRestTransparentAtEveryLevel) {
  LitPlane plane(64, 64);
  SessionSettings settings = session_settings(2, 16);
  settings.render.region_x0 = 16;
  settings.render.region_x1 = 48;
  settings.render.region_y0 = 0;
  settings.render.region_y1 = 32;  // the top half, rows from the top
  RenderSession session(plane.scene, settings);
  session.start();
  SessionPicture picture;
  uint64_t seen = 0;
  ASSERT_TRUE(wait_for([&] {
    if (!session.picture(seen, picture)) return false;
    seen = picture.version;
    // Bottom-up rows: the bottom-left corner is outside the border, the top centre inside.
    EXPECT_EQ((*picture.rgba)[3], 0.0f);
    const size_t top_centre = (size_t(picture.height - 1) * picture.width + picture.width / 2) * 4;
    EXPECT_EQ((*picture.rgba)[top_centre + 3], 1.0f);
    return picture.complete;
  }));
}

// The scene's concurrency contract (scene.h) holds for the session: a wave holds the scene's
// RenderScope, so an edit that does not pause the session fails instead of racing the wave; between
// begin_edit() and end_edit() the scene is free and edits show in the next picture.
TEST(RenderSession, TheSceneIsLockedWhileAWaveReadsItAndFreeBetweenBeginAndEndEdit) {
  LitPlane plane(256, 256);
  RenderSession session(plane.scene, session_settings(1 << 20, 0));  // never completes: a wave is always in flight
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture); }));
  LightDesc sun;  // the plane's own sun: an edit that changes nothing where it gets through
  sun.type = LightType::Sun;
  sun.energy = 2.0f;
  int refused = 0;
  for (int i = 0; i < 1000 && refused == 0; ++i) {
    try {
      plane.scene.replace_light(0, sun);
    } catch (const BusyError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("begin_edit"), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(refused, 1);
  session.begin_edit();
  EXPECT_FALSE(plane.scene.rendering());
  plane.scene.replace_material(plane.material, lambert(0.8f));
  const uint64_t version = session.end_edit(kSessionSceneChanged);
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, picture) && picture.scene_version >= version; }));
  EXPECT_NEAR(centre_red(picture), 0.8f * 2.0f / kPi, 1e-4f);
  session.stop();
  EXPECT_FALSE(plane.scene.rendering());
  RenderSettings settings;
  settings.samples = 1;
  EXPECT_NO_THROW(render(plane.scene, settings));
}

// view_settle_seconds: after a view change alone only its first (coarse) picture renders until
// no other view came for that long; an edit refines at once.
TEST(RenderSession, AViewChangeRefinesOnlyOnceTheViewSettled) {
  LitPlane plane(256, 256);
  SessionSettings settings = session_settings(2, 16);
  settings.view_settle_seconds = 1.0;
  RenderSession session(plane.scene, settings);
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture) && picture.complete; }));  // the start does not wait
  // Two views in a row (an orbit): the second comes before the first settled.
  ASSERT_TRUE(session.wait_picture(session.set_camera(camera_looking_down(200, 200)), 60.0, picture));
  ASSERT_TRUE(session.wait_picture(session.set_camera(camera_looking_down(210, 200)), 60.0, picture));
  EXPECT_GT(picture.divider, 1);
  SessionPicture next;
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, next); }));
  EXPECT_GE(next.published_at - picture.published_at, 1.0 - 0.01);  // the refinement waited for the view to settle
  EXPECT_LT(next.divider, picture.divider);
  EXPECT_EQ(next.scene_version, picture.scene_version);
  ASSERT_TRUE(wait_for([&] { return session.picture(next.version, picture) && picture.complete; }));
  EXPECT_EQ(picture.width, 210);

  // An edit refines at once.
  session.begin_edit();
  plane.scene.replace_material(plane.material, lambert(0.7f));
  ASSERT_TRUE(session.wait_picture(session.end_edit(kSessionSceneChanged), 60.0, picture));
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, next); }));
  EXPECT_LT(next.published_at - picture.published_at, 1.0);
}

TEST(RenderSession, AFailedStartRecoversAfterAnEdit) {
  Scene scene;  // no camera yet
  Quad quad(1.0f);
  scene.add_instance({scene.add_mesh("q", quad.arrays()), Transform{}, {}, 0});
  RenderSession session(scene, session_settings(1));
  session.start();
  ASSERT_TRUE(wait_for([&] { return session.status().state == SessionState::Failed; }));
  EXPECT_NE(session.status().error.find("no camera"), std::string::npos);
  session.begin_edit();
  scene.set_camera(camera_looking_down(8, 8));
  session.end_edit(kSessionViewChanged);
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture) && picture.complete; }));
  EXPECT_EQ(session.status().state, SessionState::Complete);
}

TEST(RenderSession, StopsWhileRenderingAndEditsWaitForNoWave) {
  LitPlane plane(1024, 1024);
  RenderSession session(plane.scene, session_settings(1 << 20, 0));  // full resolution from the start
  session.start();
  ASSERT_TRUE(wait_for([&] { return session.status().restarts >= 1; }));
  for (int i = 0; i < 20; ++i) {  // edits cancel the wave in flight
    session.begin_edit();
    plane.scene.replace_material(plane.material, lambert(0.01f * float(i)));
    session.end_edit(kSessionSceneChanged);
  }
  session.stop();
  EXPECT_EQ(session.status().state, SessionState::Stopped);
  EXPECT_GE(session.status().cancelled_waves, 1u);
  session.stop();  // idempotent
}

// Thread name -> nice values of this process's threads whose name starts with "morpho-".
std::multimap<std::string, int> session_threads() {
  std::multimap<std::string, int> out;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    std::getline(comm, name);
    if (name.rfind("morpho-", 0) != 0) continue;
    const int tid = std::stoi(task.path().filename().string());
    out.emplace(name, getpriority(PRIO_PROCESS, id_t(tid)));
  }
  return out;
}

size_t thread_count() {
  return size_t(std::distance(std::filesystem::directory_iterator("/proc/self/task"), std::filesystem::directory_iterator()));
}

TEST(RenderSession, WavesRunOnItsOwnLowerPriorityThreadsThatEndWithIt) {
  LitPlane plane;
  render(plane.scene, RenderSettings{});  // TBB's shared workers exist before the count
  SessionSettings settings = session_settings(1 << 20);
  settings.render.threads = 2;  // more than the machine runs would be clamped to its cores
  const size_t waves = std::min<size_t>(2, std::max(1u, std::thread::hardware_concurrency()));
  settings.thread_nice = 5;
  const int base = getpriority(PRIO_PROCESS, 0);
  const size_t before = thread_count();
  for (int round = 0; round < 3; ++round) {
    RenderSession session(plane.scene, settings);
    session.start();
    SessionPicture picture;
    ASSERT_TRUE(wait_for([&] { return session.picture(0, picture); }));
    // The wave threads name themselves when they first run.
    ASSERT_TRUE(wait_for([&] { return session_threads().count("morpho-wave") == waves; }));
    const auto threads = session_threads();
    EXPECT_EQ(thread_count(), before + 1 + waves);  // the session thread and its wave threads
    for (const auto& [name, nice] : threads) EXPECT_EQ(nice, std::min(19, base + 5)) << name;
  }
  EXPECT_TRUE(session_threads().empty());
  EXPECT_EQ(thread_count(), before);
  EXPECT_EQ(getpriority(PRIO_PROCESS, 0), base);
}

TEST(RenderSession, AHugeThreadCountIsClampedToTheMachine) {
  LitPlane plane;
  SessionSettings settings = session_settings(1 << 20);
  settings.render.threads = 100000;  // as render(): more threads than cores only cost memory
  RenderSession session(plane.scene, settings);
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture); }));
  const size_t cores = std::max(1u, std::thread::hardware_concurrency());
  ASSERT_TRUE(wait_for([&] { return session_threads().count("morpho-wave") == cores; }));
  EXPECT_EQ(session_threads().count("morpho-wave"), cores);
}

TEST(RenderSession, SettingsChangeRestartsWithTheNewSampleCount) {
  LitPlane plane;
  RenderSession session(plane.scene, session_settings(2));
  session.start();
  SessionPicture picture;
  ASSERT_TRUE(wait_for([&] { return session.picture(0, picture) && picture.complete; }));
  const uint64_t version = session.set_settings(session_settings(5));
  ASSERT_TRUE(wait_for([&] { return session.picture(picture.version, picture) && picture.scene_version >= version && picture.complete; }));
  EXPECT_EQ(picture.samples, 5);
  EXPECT_EQ(session.status().frames_built, 2u);
  EXPECT_THROW(session.end_edit(0), InputError);
}

}  // namespace
}  // namespace morpho
