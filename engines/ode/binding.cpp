#include "binding.hpp"

#include <cstdarg>
#include <cstdio>

#include <mutex>
#include <stdexcept>
#include <string>

namespace ff::ode {

namespace {

// ODE's default handlers abort the process on an error and print solver messages ("LCP
// internal error") to stderr. An error becomes an exception, which core records as a
// `failure: simulation`; messages are counted, not printed.
thread_local long g_ode_messages = 0;
[[noreturn]] void ode_error(int num, const char* msg, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, msg, ap);
  throw std::runtime_error("ODE error " + std::to_string(num) + ": " + buf);
}
void ode_message(int, const char*, va_list) { ++g_ode_messages; }

}  // namespace

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&ode_error);
    dSetDebugHandler(&ode_error);
    dSetMessageHandler(&ode_message);
  });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

void to_ode(const Mat3& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 4 + j] = R(i, j);
    out[i * 4 + 3] = 0;
  }
}

Mat3 from_ode(const dReal* R) {
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R[i * 4 + j];
  return M;
}

void save_bodies(const std::vector<dBodyID>& bodies, std::vector<SavedBody>& saved) {
  saved.resize(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    dBodyID b = bodies[i];
    if (!b) continue;
    SavedBody& s = saved[i];
    const dReal *p = dBodyGetPosition(b), *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b), *q = dBodyGetQuaternion(b);
    for (int a = 0; a < 3; ++a) {
      s.p[a] = p[a];
      s.v[a] = v[a];
      s.w[a] = w[a];
    }
    for (int a = 0; a < 4; ++a) s.q[a] = q[a];
  }
}

void restore_bodies(const std::vector<dBodyID>& bodies, const std::vector<SavedBody>& saved) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    dBodyID b = bodies[i];
    if (!b) continue;
    const SavedBody& s = saved[i];
    dBodySetPosition(b, s.p[0], s.p[1], s.p[2]);
    dBodySetQuaternion(b, s.q);
    dBodySetLinearVel(b, s.v[0], s.v[1], s.v[2]);
    dBodySetAngularVel(b, s.w[0], s.w[1], s.w[2]);
  }
}

}  // namespace ff::ode
