#include "render/render_session.h"

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace morpho {
namespace {

// Blender draws the picture as a half-float texture: values above the half range become inf
// (a black viewport, shared/TOOLCHAIN.md). The core never writes non-finite values; be safe.
constexpr float kHalfMax = 65504.0f;
// The first picture after a change, when this small (a coarse level), renders on the session
// thread itself: it is the one the user (a redraw) waits for, and waking the wave threads, which
// yield to everything else, would cost more than its few milliseconds of work. The levels after
// it go to the lowered-priority wave threads however small: while the view keeps changing (an
// orbit) refining the last view must not take the cores Blender draws with.
constexpr int64_t kInlinePixels = 128 * 128;

RenderSettings settings_at_divider(const RenderSettings& settings, int divider) {
  RenderSettings out = settings;
  if (divider > 1 && settings.region_x1 > settings.region_x0 && settings.region_y1 > settings.region_y0) {
    out.region_x0 = settings.region_x0 / divider;
    out.region_y0 = settings.region_y0 / divider;
    out.region_x1 = (settings.region_x1 + divider - 1) / divider;
    out.region_y1 = (settings.region_y1 + divider - 1) / divider;
  }
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// steady_clock now, in seconds (Python's time.monotonic() on Linux).
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Linux's nice is per thread (setpriority on the thread id). Only the wave threads take it:
// they call no TBB, so no thread of TBB's shared pool is created by them and inherits it (or
// their name), and they end with the session. Best effort.
void name_and_lower_priority(const char* name, int nice) {
  pthread_setname_np(pthread_self(), name);
  if (nice > 0) {
    const id_t tid = id_t(syscall(SYS_gettid));
    setpriority(PRIO_PROCESS, tid, std::min(19, getpriority(PRIO_PROCESS, tid) + nice));
  }
}

}  // namespace

const char* session_state_name(SessionState state) {
  switch (state) {
    case SessionState::Idle: return "idle";
    case SessionState::Rendering: return "rendering";
    case SessionState::Complete: return "complete";
    case SessionState::Failed: return "failed";
    case SessionState::Stopped: return "stopped";
  }
  return "";
}

int start_resolution_divider(int width, int height, int start_resolution, int pixel_size) {
  int divider = std::max(1, pixel_size);
  if (start_resolution <= 0) return divider;
  const int64_t limit = int64_t(start_resolution) * start_resolution;
  while (int64_t(std::max(1, width / divider)) * std::max(1, height / divider) > limit && divider < (1 << 20)) divider *= 2;
  return divider;
}

RenderSession::RenderSession(Scene& scene, const SessionSettings& settings) : scene_(scene), settings_(settings) {}

RenderSession::~RenderSession() { stop(); }

void RenderSession::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (started_) return;
  started_ = true;
  requested_at_ = steady_seconds();
  status_.state = SessionState::Rendering;
  thread_ = std::thread([this] { run(); });
}

void RenderSession::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    cancel_.store(true);
    work_cv_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  status_.state = SessionState::Stopped;
}

void RenderSession::begin_edit() {
  std::unique_lock<std::mutex> lock(mutex_);
  ++pauses_;
  cancel_.store(true);
  idle_cv_.wait(lock, [&] { return !busy_; });
}

uint64_t RenderSession::end_edit(unsigned changes) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pauses_ == 0) throw InputError("render session: end_edit() without begin_edit()");
  --pauses_;
  if (changes) {
    pending_changes_ |= changes;
    restart_pending_ = true;
    requested_at_ = steady_seconds();
    ++scene_version_;
  }
  if (pauses_ == 0) work_cv_.notify_all();
  return scene_version_;
}

uint64_t RenderSession::request_restart_locked(unsigned changes) {
  pending_changes_ |= changes;
  restart_pending_ = true;
  requested_at_ = steady_seconds();
  cancel_.store(true);
  work_cv_.notify_all();
  return ++scene_version_;
}

uint64_t RenderSession::set_settings(const SessionSettings& settings) {
  std::lock_guard<std::mutex> lock(mutex_);
  settings_ = settings;
  return request_restart_locked(kSessionSettingsChanged);
}

uint64_t RenderSession::set_camera(const CameraDesc& camera) {
  const Camera validated(camera);  // throws InputError here, not on the session thread
  std::lock_guard<std::mutex> lock(mutex_);
  pending_camera_ = camera;
  return request_restart_locked(kSessionViewChanged);
}

bool RenderSession::picture(uint64_t newer_than, SessionPicture& out) const {
  std::lock_guard<std::mutex> lock(picture_mutex_);
  if (!picture_.rgba || picture_.version <= newer_than) return false;
  out = picture_;
  return true;
}

bool RenderSession::wait_picture(uint64_t scene_version, double seconds, SessionPicture& out) const {
  std::unique_lock<std::mutex> lock(picture_mutex_);
  const bool ready = picture_cv_.wait_for(lock, std::chrono::duration<double>(seconds), [&] {
    return picture_.rgba && picture_.scene_version >= scene_version;
  });
  if (ready) out = picture_;
  return ready;
}

SessionStatus RenderSession::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SessionStatus s = status_;
  s.scene_version = scene_version_;
  return s;
}

// The session thread keeps its priority and name (threads it makes through TBB inherit both);
// it prepares, publishes and waits while its wave threads render.
void RenderSession::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  thread_nice_ = settings_.thread_nice;
  for (;;) {
    // Work: a restart asked for, or more waves while rendering (once a view change has settled).
    // A failed restart waits for an edit.
    for (;;) {
      const bool settling = std::chrono::steady_clock::now() < settle_until_;
      if (stop_ || (pauses_ == 0 && (restart_pending_ || (status_.state == SessionState::Rendering && !settling)))) break;
      if (settling) work_cv_.wait_until(lock, settle_until_);
      else work_cv_.wait(lock);
    }
    if (stop_) break;
    busy_ = true;
    cancel_.store(false);
    const bool restarting = restart_pending_;
    Restart request{pending_changes_, settings_, scene_version_, std::move(pending_camera_), requested_at_};
    pending_camera_.reset();
    restart_pending_ = false;
    pending_changes_ = 0;
    lock.unlock();

    std::string failure;
    try {
      // No edit runs now (pauses_ was 0 when this work was taken): the scene is this thread's.
      if (restarting && request.camera) scene_.set_camera(*request.camera);
      // The scene's concurrency contract (render/scene.h): locked while this thread reads it, so
      // an edit not made between begin_edit() and end_edit() fails instead of racing the wave.
      const Scene::RenderScope scope(scene_, "render session");
      if (restarting) restart(request);
      render_wave();
    } catch (const std::exception& e) {
      failure = e.what();
    }

    lock.lock();
    busy_ = false;
    if (!failure.empty()) {
      film_.reset();
      frame_.reset();
      status_.state = SessionState::Failed;
      status_.error = failure;
    } else if (cancel_.load() && !stop_) {
      ++status_.cancelled_waves;
      restart_pending_ = true;  // the cancelled wave left the film part-rendered
    }
    idle_cv_.notify_all();
  }
  lock.unlock();
  stop_workers();
  lock.lock();
  film_.reset();
  frame_.reset();
  busy_ = false;
  idle_cv_.notify_all();
}

void RenderSession::start_workers(int count, int nice) {
  std::lock_guard<std::mutex> lock(wave_mutex_);
  workers_stop_ = false;
  // Each wave thread starts from the current wave generation: a wave started before it runs is
  // still its to help with, or the session would wait for it forever.
  const uint64_t generation = wave_generation_;
  for (int i = 0; i < count; ++i) workers_.emplace_back([this, nice, generation] { worker_loop(nice, generation); });
}

void RenderSession::stop_workers() {
  {
    std::lock_guard<std::mutex> lock(wave_mutex_);
    workers_stop_ = true;
  }
  wave_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
}

void RenderSession::worker_loop(int nice, uint64_t seen) {
  name_and_lower_priority("morpho-wave", nice);
  std::unique_lock<std::mutex> lock(wave_mutex_);
  for (;;) {
    wave_cv_.wait(lock, [&] { return workers_stop_ || wave_generation_ != seen; });
    if (workers_stop_) return;
    seen = wave_generation_;
    lock.unlock();
    work_on_tiles();
    lock.lock();
    if (--wave_active_ == 0) wave_done_cv_.notify_all();
  }
}

void RenderSession::work_on_tiles() {
  RenderStats stats;
  try {
    const Tile film_area{0, 0, film_->width(), film_->height()};
    for (int64_t i; (i = wave_next_.fetch_add(1)) < level_tiles_.count();) {
      if (cancel_.load(std::memory_order_relaxed)) break;
      render_tile(*frame_, *level_camera_, *film_, film_area, level_tiles_.at(i), wave_range_, cancel_, stats);
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(wave_mutex_);
    if (!wave_failure_) wave_failure_ = std::current_exception();
    cancel_.store(true);
  }
  std::lock_guard<std::mutex> lock(wave_mutex_);
  wave_stats_.rays += stats.rays;
  wave_stats_.dropped_samples += stats.dropped_samples;
  wave_stats_.clamped_samples += stats.clamped_samples;
}

void RenderSession::render_wave_tiles(SampleRange range) {
  {
    std::lock_guard<std::mutex> lock(wave_mutex_);
    wave_range_ = range;
    wave_next_.store(0);
    wave_active_ = int(workers_.size());
    wave_failure_ = nullptr;
    ++wave_generation_;
  }
  wave_cv_.notify_all();
  std::unique_lock<std::mutex> lock(wave_mutex_);
  wave_done_cv_.wait(lock, [&] { return wave_active_ == 0; });
  if (wave_failure_) std::rethrow_exception(wave_failure_);
}

void RenderSession::restart(const Restart& request) {
  current_ = request;
  timings_ = SessionTimings{};
  timings_.requested_at = request.requested_at;
  timings_.restart_at = steady_seconds();
  const RenderSettings& settings = request.settings.render;
  // More threads than the machine runs only cost memory (and 10^5 of them exhaust it).
  const int available = std::max(1, int(std::thread::hardware_concurrency()));
  const int threads = settings.threads > 0 ? std::min(settings.threads, available) : available;
  if (threads != thread_count_) {
    stop_workers();
    start_workers(threads, thread_nice_);
    thread_count_ = threads;
  }
  if (!scene_.camera_desc()) throw InputError("the scene has no camera");
  film_.reset();
  // A view change alone keeps the frame: the BVH, shading and spectral tables do not depend on it.
  const bool rebuild = !frame_ || (request.changes & (kSessionSceneChanged | kSessionSettingsChanged));
  if (rebuild) {
    frame_.reset();
    frame_ = std::make_unique<RenderFrame>(scene_, settings);
    timings_.frame = frame_->timings();
    timings_.frame_built = true;
  } else {
    const auto commit_start = std::chrono::steady_clock::now();
    scene_.ensure_prepared();
    timings_.frame.bvh = seconds_since(commit_start);
  }
  full_camera_ = *scene_.camera_desc();
  const Camera full(full_camera_);
  final_divider_ = std::max(1, request.settings.pixel_size);
  divider_ = start_resolution_divider(full.width(), full.height(), request.settings.start_resolution, final_divider_);
  samples_done_ = 0;
  seconds_per_sample_ = 0.0;
  restart_time_ = std::chrono::steady_clock::now();
  new_level_film();
  std::lock_guard<std::mutex> lock(mutex_);
  ++status_.restarts;
  if (rebuild) ++status_.frames_built;
  status_.state = SessionState::Rendering;
  status_.error.clear();
}

void RenderSession::new_level_film() {
  level_camera_ = std::make_unique<Camera>(camera_at_resolution_divider(full_camera_, divider_));
  // Camera samples carry a time exactly when the scene's do (something moves over the shutter).
  level_camera_->set_time_sampled(scene_.has_motion());
  const RenderSettings level = settings_at_divider(frame_->settings(), divider_);
  level_tiles_ = make_tiles(level_camera_->width(), level_camera_->height(), level);
  film_.reset();
  // The picture covers the whole view (with a render border only its tiles render, the rest
  // stays empty); only Combined is drawn: the parts are summed per sample (no second image,
  // film.h).
  film_ = std::make_unique<Film>(level_camera_->width(), level_camera_->height(), frame_->basis(), false, false);
}

void RenderSession::render_wave() {
  const int target = current_.settings.render.samples;
  const bool final_level = divider_ == final_divider_;
  SampleRange range{0, 1, target};
  if (final_level) {
    int count = 1;
    if (seconds_per_sample_ > 0.0) count = int(current_.settings.wave_seconds / seconds_per_sample_);
    range = {samples_done_, std::clamp(count, 1, target - samples_done_), target};
  }
  const auto start = std::chrono::steady_clock::now();
  const bool first_picture = timings_.waves == 0;  // of this restart (publish() counts them)
  if (first_picture && int64_t(level_camera_->width()) * level_camera_->height() <= kInlinePixels) {
    RenderStats stats;
    const Tile film_area{0, 0, film_->width(), film_->height()};
    for (int64_t i = 0; i < level_tiles_.count(); ++i) {
      if (cancel_.load(std::memory_order_relaxed)) break;
      render_tile(*frame_, *level_camera_, *film_, film_area, level_tiles_.at(i), range, cancel_, stats);
    }
  } else {
    render_wave_tiles(range);
  }
  if (cancel_.load()) return;
  const double wave_seconds = seconds_since(start);
  if (final_level) {
    seconds_per_sample_ = wave_seconds / range.count;
    samples_done_ += range.count;
  }
  const bool complete = final_level && samples_done_ >= target;
  publish(complete, wave_seconds);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.waves;
    if (complete) status_.state = SessionState::Complete;
    // The first picture of a new view is out: refine it only once the view has stayed still for
    // view_settle_seconds (while it keeps changing, an orbit, every refinement would be thrown
    // away by the next view after taking the CPU the UI draws with). Edits refine at once.
    const bool view_only = current_.changes == kSessionViewChanged;
    settle_until_ = timings_.waves == 1 && view_only && current_.settings.view_settle_seconds > 0.0
                        ? std::chrono::steady_clock::now() +
                              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(current_.settings.view_settle_seconds))
                        : std::chrono::steady_clock::time_point{};
  }
  if (!final_level) {
    divider_ = std::max(final_divider_, divider_ / 2);
    new_level_film();
  }
}

void RenderSession::publish(bool complete, double wave_seconds) {
  const auto start = std::chrono::steady_clock::now();
  const bool transparent = current_.settings.render.transparent;
  FilmPasses passes = film_->resolve(transparent, /*rows_bottom_up=*/true);
  auto rgba = std::make_shared<PixelBuffer>(std::move(passes.combined));
  PixelBuffer& v = *rgba;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, v.size(), 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) v[i] = std::isfinite(v[i]) ? std::clamp(v[i], -kHalfMax, kHalfMax) : 0.0f;
  });
  ++timings_.waves;
  timings_.wave_seconds = wave_seconds;
  timings_.publish_seconds = seconds_since(start);
  std::lock_guard<std::mutex> lock(picture_mutex_);
  SessionPicture next;
  next.rgba = std::move(rgba);
  next.width = film_->width();
  next.height = film_->height();
  next.divider = divider_;
  next.samples = divider_ == final_divider_ ? samples_done_ : 1;
  next.target_samples = current_.settings.render.samples;
  next.version = picture_.version + 1;
  next.scene_version = current_.scene_version;
  next.seconds = seconds_since(restart_time_);
  next.published_at = steady_seconds();
  next.complete = complete;
  next.timings = timings_;
  picture_ = std::move(next);
  picture_cv_.notify_all();  // wait_picture()
}

}  // namespace morpho
