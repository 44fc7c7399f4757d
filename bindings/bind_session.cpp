// morpho_core.RenderSession: the progressive, persistent render of a Scene that the Rendered
// viewport draws (core/render/render_session.h). The session's thread never takes the GIL;
// calls that wait for it (begin_edit, stop) release the GIL while they wait.
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>

#include "bindings.h"
#include "py_scene.h"
#include "scene_desc.h"

namespace morpho::bindings {
namespace {

SessionSettings session_settings(const py::object& settings, int pixel_size, int start_resolution, double wave_seconds,
                                 int thread_nice, double view_settle_seconds) {
  if (pixel_size < 1) throw py::value_error("render session: pixel_size must be at least 1");
  if (!(view_settle_seconds >= 0.0 && view_settle_seconds <= 60.0)) {
    throw py::value_error("render session: view_settle_seconds must be within 0 to 60");
  }
  if (start_resolution < 0) throw py::value_error("render session: start_resolution must not be negative");
  if (!(wave_seconds > 0.0)) throw py::value_error("render session: wave_seconds must be positive");
  SessionSettings s;
  s.render = settings_from_dict(settings);
  s.render.rows_bottom_up = true;  // pictures are drawn as textures: row 0 at the bottom
  s.render.spectral_exr_path.clear();
  s.render.spectrum_output = false;
  s.render.hybrid_passes = false;
  s.pixel_size = pixel_size;
  s.start_resolution = start_resolution;
  s.wave_seconds = wave_seconds;
  s.thread_nice = std::clamp(thread_nice, 0, 19);
  s.view_settle_seconds = view_settle_seconds;
  return s;
}

class PySession {
 public:
  PySession(const py::object& scene, const py::object& settings, int pixel_size, int start_resolution, double wave_seconds,
            int thread_nice, double view_settle_seconds)
      : scene_object_(scene), scene_(scene.cast<PyScene*>()), thread_nice_(thread_nice), view_settle_(view_settle_seconds) {
    session_ = std::make_unique<RenderSession>(
        scene_->scene(),
        session_settings(settings, pixel_size, start_resolution, wave_seconds, thread_nice, view_settle_seconds));
    scene_->attach(session_.get());
  }
  // The thread never takes the GIL, so joining it with the GIL held cannot deadlock (and works
  // while the interpreter shuts down).
  ~PySession() { finish(); }

  void start() {
    if (stopped_) throw py::value_error("render session: it was stopped; create a new one");
    session_->start();
  }
  void stop() {
    py::gil_scoped_release release;
    session_->stop();
    detach();
  }
  void begin_edit() {
    py::gil_scoped_release release;
    session_->begin_edit();
  }
  uint64_t end_edit(unsigned changes) { return session_->end_edit(changes); }
  uint64_t set_settings(const py::object& settings, int pixel_size, int start_resolution, double wave_seconds) {
    const SessionSettings s =
        session_settings(settings, pixel_size, start_resolution, wave_seconds, thread_nice_, view_settle_);
    py::gil_scoped_release release;
    return session_->set_settings(s);
  }

  uint64_t set_camera(const py::object& desc) {
    const CameraDesc camera = camera_from_dict(desc);
    return session_->set_camera(camera);
  }

  py::object picture(uint64_t newer_than) const {
    SessionPicture p;
    if (!session_->picture(newer_than, p)) return py::none();
    return picture_dict(p);
  }

  py::object wait_picture(uint64_t scene_version, double seconds) const {
    SessionPicture p;
    bool ready;
    {
      py::gil_scoped_release release;
      ready = session_->wait_picture(scene_version, seconds, p);
    }
    return ready ? py::object(picture_dict(p)) : py::none();
  }

  static py::dict picture_dict(const SessionPicture& p) {
    // Zero-copy and read-only: the array keeps the session's buffer alive.
    auto* owner = new std::shared_ptr<const PixelBuffer>(p.rgba);
    py::capsule release(owner, [](void* o) { delete static_cast<std::shared_ptr<const PixelBuffer>*>(o); });
    py::array_t<float> pixels({py::ssize_t(p.height), py::ssize_t(p.width), py::ssize_t(4)}, p.rgba->data(), release);
    pixels.attr("setflags")(py::arg("write") = false);
    py::dict out;
    out["pixels"] = pixels;
    out["width"] = p.width;
    out["height"] = p.height;
    out["divider"] = p.divider;
    out["samples"] = p.samples;
    out["target_samples"] = p.target_samples;
    out["version"] = p.version;
    out["scene_version"] = p.scene_version;
    out["seconds"] = p.seconds;
    out["published_at"] = p.published_at;
    out["complete"] = p.complete;
    const SessionTimings& t = p.timings;
    py::dict timings;  // render_session.h, SessionTimings
    timings["requested_at"] = t.requested_at;
    timings["restart_at"] = t.restart_at;
    timings["frame_built"] = t.frame_built;
    timings["bvh_seconds"] = t.frame.bvh;
    timings["shading_seconds"] = t.frame.shading;
    timings["spectral_seconds"] = t.frame.spectral;
    timings["integrator_seconds"] = t.frame.integrator;
    timings["waves"] = t.waves;
    timings["wave_seconds"] = t.wave_seconds;
    timings["publish_seconds"] = t.publish_seconds;
    out["timings"] = timings;
    return out;
  }

  py::dict status() const {
    const SessionStatus s = session_->status();
    py::dict out;
    out["state"] = session_state_name(s.state);
    out["error"] = s.error;
    out["scene_version"] = s.scene_version;
    out["restarts"] = s.restarts;
    out["frames_built"] = s.frames_built;
    out["waves"] = s.waves;
    out["cancelled_waves"] = s.cancelled_waves;
    return out;
  }

 private:
  void detach() {
    if (!stopped_) scene_->detach();
    stopped_ = true;
  }
  void finish() {
    session_->stop();
    detach();
  }

  py::object scene_object_;  // keeps the Scene alive while the session reads it
  PyScene* scene_;
  int thread_nice_;
  double view_settle_;
  std::unique_ptr<RenderSession> session_;
  bool stopped_ = false;
};

}  // namespace

void bind_session(py::module_& m) {
  m.attr("SESSION_VIEW_CHANGED") = unsigned(kSessionViewChanged);
  m.attr("SESSION_SCENE_CHANGED") = unsigned(kSessionSceneChanged);
  py::class_<PySession>(m, "RenderSession",
                        "A progressive render of a Scene on a background thread (the Rendered viewport): coarse "
                        "pictures first (start_resolution^2 pixels, Cycles' Start Pixels), then samples accumulating "
                        "at 1/pixel_size of the camera's resolution up to settings['samples']. Edit the scene "
                        "between begin_edit() and end_edit(), or call its methods directly (each pauses the session); "
                        "the session restarts from the coarse pictures. Once complete, the picture equals "
                        "Scene.render() of the same settings.")
      .def(py::init<const py::object&, const py::object&, int, int, double, int, double>(), py::arg("scene"),
           py::arg("settings") = py::none(), py::arg("pixel_size") = 1, py::arg("start_resolution") = 64,
           py::arg("wave_seconds") = 0.2, py::arg("thread_nice") = 0, py::arg("view_settle_seconds") = 0.0,
           "thread_nice: how much lower the priority of the session's render threads is (Linux nice), so "
           "that an interactive render leaves the UI thread the CPU it needs. view_settle_seconds: after a "
           "view change alone (set_camera), its first picture renders at once and the finer ones once no "
           "other view came for this long (an orbit renders first pictures only); 0: at once.")
      .def("start", &PySession::start, "Starts rendering on the session's thread.")
      .def("stop", &PySession::stop, "Cancels the wave in flight and joins the thread (idempotent).")
      .def("begin_edit", &PySession::begin_edit,
           "Pauses: returns once no wave reads the scene. Nestable; pair with end_edit().")
      .def("end_edit", &PySession::end_edit, py::arg("changes") = unsigned(kSessionSceneChanged),
           "Ends an edit; changes: SESSION_SCENE_CHANGED (rebuild shading) or SESSION_VIEW_CHANGED (camera only), "
           "0 for none. Returns the scene version the next pictures show.")
      .def("set_settings", &PySession::set_settings, py::arg("settings"), py::arg("pixel_size") = 1,
           py::arg("start_resolution") = 64, py::arg("wave_seconds") = 0.2,
           "New render settings, applied like set_camera. Returns the scene version the next pictures show.")
      .def("set_camera", &PySession::set_camera, py::arg("desc"),
           "A new view (a camera dict), applied at the session's next restart without waiting for the wave in "
           "flight; ValueError for an invalid camera. Returns the scene version the next pictures show.")
      .def("picture", &PySession::picture, py::arg("newer_than") = 0,
           "The latest picture if its version is above newer_than, else None: a dict with 'pixels' (H, W, 4) "
           "float32, read-only, rows bottom-up, finite and within the half-float range; 'width', 'height', "
           "'divider', 'samples', 'target_samples', 'version', 'scene_version', 'seconds' (since the restart), "
           "'published_at' (time.monotonic() clock), 'complete', 'timings' (where the time since the change it "
           "shows went: 'requested_at', 'restart_at' (time.monotonic()), 'frame_built', 'bvh_seconds', "
           "'shading_seconds', 'spectral_seconds', 'integrator_seconds', 'waves', 'wave_seconds', "
           "'publish_seconds').")
      .def("wait_picture", &PySession::wait_picture, py::arg("scene_version"), py::arg("seconds"),
           "Waits (GIL released) up to `seconds` for a picture showing scene_version or later; the picture "
           "dict, or None on timeout.")
      .def("status", &PySession::status,
           "{'state': 'idle'|'rendering'|'complete'|'failed'|'stopped', 'error', 'scene_version', 'restarts', "
           "'frames_built', 'waves', 'cancelled_waves'}");
}

}  // namespace morpho::bindings
