// A persistent, progressive render of one scene while it changes: the Rendered viewport.
//
// As Cycles' viewport session does:
//   - a background thread renders in waves. The first pictures are coarse (the resolution is
//     divided so that a picture has about start_resolution^2 pixels, Cycles' "Start Pixels"),
//     each next picture halves the divider down to pixel_size, then camera samples accumulate
//     at that resolution up to settings.samples. Every finished wave publishes a picture that
//     the caller draws whenever it wants (picture()).
//   - after a view change alone, the refinement waits view_settle_seconds for the view to stay
//     still (an orbit renders only first pictures, as fast as the UI can draw them).
//   - edits happen between waves: begin_edit() cancels the wave in flight (its tiles stop at
//     their next pixel row) and parks the thread; the caller edits the Scene; end_edit() says
//     what changed and the session restarts from the coarse level. A view change keeps the
//     frame (shading, spectral tables, integrator); a scene change rebuilds it, while the
//     Scene's own edits keep the BVHs they did not touch.
//   - the pictures are render()'s: the same RenderFrame and render_tile(), and once all
//     samples are in, the same samples (seed, stratification over settings.samples).
//   - the waves run on the session's own threads (not TBB's shared workers) at a lowered
//     priority (thread_nice): an interactive render must leave Blender's UI thread, and on a
//     machine without a GPU its software rasteriser, the CPU they need to draw it. The coarse
//     pictures (a few thousand pixels) render on the session thread without that hand-off.
//
// Thread safety: every public member may be called from any thread; the Scene must only be
// touched between begin_edit() and end_edit() while the session exists.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "base/pixel_buffer.h"
#include "render/film.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace morpho {

struct SessionSettings {
  RenderSettings render;      // samples: per pixel to reach; region: the render border (full-resolution pixels)
  int pixel_size = 1;         // the final pictures have 1/pixel_size of the camera's resolution
  int start_resolution = 64;  // first picture: about start_resolution^2 pixels; 0 starts at pixel_size
  double wave_seconds = 0.2;  // a wave at the final resolution takes about this long (at least 1 sample)
  int thread_nice = 0;        // raises the wave threads' nice value (Linux), e.g. 10 for the viewport
  // After a view change alone (set_camera, or end_edit(kSessionViewChanged)), the levels after its
  // first picture start once no other view came for this long: during an orbit only the first
  // pictures render, leaving the CPU to the UI drawing them. 0: refine at once.
  double view_settle_seconds = 0.0;
};

// Where the time to a picture went since the change it shows was asked for (steady_clock
// seconds, as published_at): requested_at (start(), end_edit(), set_camera(), set_settings())
// -> restart_at (the session thread takes the change once the wave in flight has stopped) ->
// the frame (built for a scene or settings change; a view change only commits the BVH) -> the
// waves of this restart, the last of which took wave_seconds -> publish_seconds (film to
// picture) -> published_at.
struct SessionTimings {
  double requested_at = 0.0, restart_at = 0.0;
  bool frame_built = false;
  FrameTimings frame;
  int waves = 0;               // published in this restart, this one included
  double wave_seconds = 0.0;   // this picture's wave
  double publish_seconds = 0.0;
};

struct SessionPicture {
  std::shared_ptr<const PixelBuffer> rgba;  // width * height * 4 floats, rows bottom-up (Blender's order)
  int width = 0, height = 0;
  int divider = 1;       // the picture covers the camera's view at 1/divider of its resolution
  int samples = 0;       // per pixel in this picture
  int target_samples = 0;
  uint64_t version = 0;        // counts the pictures this session published
  uint64_t scene_version = 0;  // the edit generation it shows (end_edit's return value)
  double seconds = 0.0;        // from its restart's frame being ready until it was published (timings: from the request)
  double published_at = 0.0;   // steady_clock time in seconds (on Linux: Python's time.monotonic())
  bool complete = false;       // all samples at the final resolution
  SessionTimings timings;
};

enum class SessionState { Idle, Rendering, Complete, Failed, Stopped };
const char* session_state_name(SessionState state);

struct SessionStatus {
  SessionState state = SessionState::Idle;
  std::string error;     // why the last restart failed (state Failed)
  uint64_t scene_version = 0;
  uint64_t restarts = 0;  // frames (re)started
  uint64_t frames_built = 0;  // RenderFrames built: a view change does not build one
  uint64_t waves = 0;     // waves finished (published)
  uint64_t cancelled_waves = 0;
};

// What an edit changed, for end_edit().
enum SessionChange : unsigned {
  kSessionViewChanged = 1u,      // camera or resolution only: new films
  kSessionSceneChanged = 2u,     // geometry, materials, lights, world: the frame is rebuilt
  kSessionSettingsChanged = 4u,  // render settings: the frame is rebuilt
};

class RenderSession {
 public:
  // The view is the scene's camera (Scene::set_camera between edits moves it).
  RenderSession(Scene& scene, const SessionSettings& settings);
  ~RenderSession();  // stop()
  RenderSession(const RenderSession&) = delete;
  RenderSession& operator=(const RenderSession&) = delete;

  void start();  // starts the thread (once)
  void stop();   // cancels the wave in flight and joins the thread; idempotent

  // Nestable. Returns when no wave reads the scene; the thread stays parked until the last
  // end_edit(). end_edit returns the scene version the next pictures will show.
  void begin_edit();
  uint64_t end_edit(unsigned changes);
  // Without waiting for the wave in flight (it is cancelled; the session thread applies the
  // change at its next restart), so a view that changes every redraw never blocks the caller
  // on render threads that run at a lower priority. Both return the scene version the next
  // pictures show; set_camera throws InputError for an invalid camera (and changes nothing).
  uint64_t set_settings(const SessionSettings& settings);
  uint64_t set_camera(const CameraDesc& camera);

  // Copies the latest picture into `out` when its version is above `newer_than`.
  bool picture(uint64_t newer_than, SessionPicture& out) const;
  // Waits up to `seconds` for a picture showing `scene_version` (or later); false on timeout.
  // The viewport waits briefly after an edit so that the redraw it is in shows the edit.
  bool wait_picture(uint64_t scene_version, double seconds, SessionPicture& out) const;
  SessionStatus status() const;

 private:
  struct Restart {
    unsigned changes = 0;
    SessionSettings settings;
    uint64_t scene_version = 0;
    std::optional<CameraDesc> camera;  // a new view to apply to the scene
    double requested_at = 0.0;         // the latest change it takes
  };
  void run();
  uint64_t request_restart_locked(unsigned changes);  // cancels the wave in flight
  void restart(const Restart& request);
  void render_wave();
  void new_level_film();
  void publish(bool complete, double wave_seconds);
  // The wave threads (settings.render.threads of them) render the tiles of each wave.
  void start_workers(int count, int nice);
  void stop_workers();
  void worker_loop(int nice, uint64_t generation);
  void render_wave_tiles(SampleRange range);  // waits for the wave threads; rethrows a failure
  void work_on_tiles();

  Scene& scene_;
  std::thread thread_;

  // Guarded by mutex_.
  mutable std::mutex mutex_;
  std::condition_variable work_cv_, idle_cv_;
  SessionSettings settings_;
  std::optional<CameraDesc> pending_camera_;
  unsigned pending_changes_ = 0;
  bool restart_pending_ = true;  // the first frame
  double requested_at_ = 0.0;    // steady seconds of the latest change asked for
  uint64_t scene_version_ = 0;
  int pauses_ = 0;
  bool busy_ = false;  // the thread is in a restart or a wave
  bool stop_ = false;
  bool started_ = false;
  SessionStatus status_;
  std::atomic<bool> cancel_{false};

  // Owned by the thread (read by others only while it is parked).
  Restart current_;
  int thread_count_ = 0, thread_nice_ = 0;  // of the running workers (threads in all, nice)
  std::unique_ptr<RenderFrame> frame_;
  std::unique_ptr<Film> film_;
  CameraDesc full_camera_;
  std::unique_ptr<Camera> level_camera_;
  TileGrid level_tiles_;
  int divider_ = 1, final_divider_ = 1;
  int samples_done_ = 0;
  SessionTimings timings_;  // of the restart in progress
  double seconds_per_sample_ = 0.0;  // at the final resolution, measured by the last wave
  std::chrono::steady_clock::time_point restart_time_;
  std::chrono::steady_clock::time_point settle_until_{};  // guarded by mutex_: no wave before it (view_settle_seconds)

  // The current wave, shared with the wave threads (guarded by wave_mutex_, tiles by wave_next_).
  std::vector<std::thread> workers_;
  std::mutex wave_mutex_;
  std::condition_variable wave_cv_, wave_done_cv_;
  uint64_t wave_generation_ = 0;
  int wave_active_ = 0;
  bool workers_stop_ = false;
  SampleRange wave_range_;
  std::atomic<int64_t> wave_next_{0};
  RenderStats wave_stats_;
  std::exception_ptr wave_failure_;

  mutable std::mutex picture_mutex_;
  mutable std::condition_variable picture_cv_;
  SessionPicture picture_;
};

// The resolution divider of the first picture: the smallest power-of-two multiple of
// pixel_size for which the picture has at most start_resolution^2 pixels (Cycles'
// calculate_resolution_divider_for_resolution).
int start_resolution_divider(int width, int height, int start_resolution, int pixel_size);

}  // namespace morpho
