// Entry point of the Python module morpho_core.
#include <new>
#include <stdexcept>
#include <string>

#include "base/error.h"
#include "bindings.h"

PYBIND11_MODULE(morpho_core, m) {
  m.doc() = "Morpho: hybrid RGB + spectral rendering core (Dong et al., CGI 2006)";
  // Bad input anywhere in the core (scene data, files, names) surfaces as ValueError with the
  // core's message.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const morpho::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::bad_alloc& e) {
      // The renderer names the frame that does not fit; anything else gets a message without
      // the C++ library's text ("std::bad_alloc").
      const std::string what = e.what();
      PyErr_SetString(PyExc_MemoryError, what.find("std::") == std::string::npos
                                             ? what.c_str()
                                             : "out of memory: an input is larger than the memory available");
    } catch (const std::length_error&) {
      PyErr_SetString(PyExc_MemoryError, "out of memory: an input asks for a buffer larger than any allocation");
    }
  });
  morpho::bindings::bind_color(m);
  morpho::bindings::bind_optics(m);
  morpho::bindings::bind_render(m);
  morpho::bindings::bind_session(m);
  morpho::bindings::bind_shading(m);
}
