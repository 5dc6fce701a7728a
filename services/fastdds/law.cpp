// law.cpp: the scenario's parameters (libfyaml on the flattened text) and the control law.
#include "law.hpp"

#include <libfyaml.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace hxfdds {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// which entry of u = (u_T, u_p, u_r, u_y) each loop (altitude, roll, pitch, yaw) drives
constexpr int kLoopOutput[kLoops] = {0, 2, 1, 3};
constexpr const char *kLoopName[kLoops] = {"altitude", "roll", "pitch", "yaw"};

using Doc = std::unique_ptr<fy_document, decltype(&fy_document_destroy)>;

// the scalar text at path below node, or "" when absent or not a scalar
std::string scalar(fy_node *node, const std::string &path)
{
  fy_node *n = fy_node_by_path(node, path.c_str(), path.size(), FYNWF_DONT_FOLLOW);
  size_t len = 0;
  const char *s = n && fy_node_is_scalar(n) ? fy_node_get_scalar(n, &len) : nullptr;
  return s ? std::string(s, len) : std::string();
}

// the number at path (YAML's .inf / -.inf included); false when absent or not a number
bool number(fy_node *node, const std::string &path, double &v)
{
  std::string s = scalar(node, path);
  if (s == ".inf" || s == "+.inf") {
    v = HUGE_VAL;
    return true;
  }
  if (s == "-.inf") {
    v = -HUGE_VAL;
    return true;
  }
  char *end = nullptr;
  v = s.empty() ? 0 : std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0';
}

// a required number; false with the key in err
bool need(fy_node *root, const std::string &path, double &v, std::string &err)
{
  if (number(root, path, v))
    return true;
  err = "the scenario has no number at " + path;
  return false;
}

// a constant reference: a bare number, or {kind: const, value: V}
bool reference(fy_node *root, const char *loop, double &v, std::string &err)
{
  std::string path = std::string("/references/") + loop;
  if (number(root, path, v))
    return true;
  if (scalar(root, path + "/kind") == "const" && number(root, path + "/value", v))
    return true;
  err = "references." + std::string(loop) + ": this controller follows constant references only";
  return false;
}

// the rotor geometry and limits
bool read_rotors(fy_node *root, Params &p, std::string &err)
{
  fy_node *geo = fy_node_by_path(root, "/plant/rotors/geometry", FY_NT, FYNWF_DONT_FOLLOW);
  int n = geo && fy_node_is_sequence(geo) ? fy_node_sequence_item_count(geo) : 0;
  if (n < 1 || n > kMaxRotors) {
    err = "plant.rotors.geometry: 1 to 8 rotors expected";
    return false;
  }
  p.n_rotors = n;
  for (int i = 0; i < n; i++) {
    fy_node *r = fy_node_sequence_get_by_index(geo, i);
    double a, s;
    if (!number(r, "/angle", a) || !number(r, "/spin", s)) {
      err = "plant.rotors.geometry[" + std::to_string(i) + "]: angle and spin expected";
      return false;
    }
    p.angle[i] = a * kDeg;
    p.spin[i] = s;
  }
  return need(root, "/plant/rotors/omega_min", p.omega_min, err) &&
         need(root, "/plant/rotors/omega_max", p.omega_max, err);
}

// the gains of the four loops and their references
bool read_loops(fy_node *root, Params &p, std::string &err)
{
  p.degrees = scalar(root, "/controller/attitude_in_degrees") == "true";
  for (int i = 0; i < kLoops; i++) {
    std::string g = std::string("/controller/") + kLoopName[i];
    Gains &k = p.gains[i];
    if (!need(root, g + "/kc", k.kc, err) || !need(root, g + "/ti", k.ti, err) ||
        !need(root, g + "/td", k.td, err))
      return false;
    number(root, g + "/u_min", k.u_min);   // optional: unbounded by default, as in the scenario
    number(root, g + "/u_max", k.u_max);
    if (!reference(root, kLoopName[i], p.ref[i], err))
      return false;
    if (i > 0)
      p.ref[i] *= kDeg;
  }
  return true;
}

// solve the 4x4 system a x = b in place by Gaussian elimination with pivoting; false if singular
bool solve4(double a[4][4], double b[4])
{
  for (int c = 0; c < 4; c++) {
    int piv = c;
    for (int r = c + 1; r < 4; r++)
      if (std::fabs(a[r][c]) > std::fabs(a[piv][c]))
        piv = r;
    if (std::fabs(a[piv][c]) < 1e-12)
      return false;
    std::swap(a[c], a[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < 4; r++) {
      double f = a[r][c] / a[c][c];
      for (int j = c; j < 4; j++)
        a[r][j] -= f * a[c][j];
      b[r] -= f * b[c];
    }
  }
  for (int c = 3; c >= 0; c--) {
    for (int j = c + 1; j < 4; j++)
      b[c] -= a[c][j] * b[j];
    b[c] /= a[c][c];
  }
  return true;
}

// the mixer row of rotor i: omega_i = row . (u_T, u_p, u_r, u_y)
std::array<double, 4> mixer_row(const Params &p, int i)
{
  return {1.0, std::cos(p.angle[i]), std::sin(p.angle[i]), p.spin[i]};
}

}  // namespace

bool read_params(const std::string &yaml, Params &p, std::string &err)
{
  Doc doc(fy_document_build_from_string(nullptr, yaml.c_str(), yaml.size()), &fy_document_destroy);
  fy_node *root = doc ? fy_document_root(doc.get()) : nullptr;
  double period = 0;
  if (!root) {
    err = "the run's scenario is not YAML";
    return false;
  }
  if (!need(root, "/controller/period", period, err) || !need(root, "/run/dt", p.dt, err))
    return false;
  p.hold = period >= 1 ? static_cast<int>(period) : 1;
  return read_rotors(root, p, err) && read_loops(root, p, err);
}

// the trim: least squares of the first state's rotor speeds through the mixer (normal equations)
void Law::take_trim(const State &s)
{
  double a[4][4] = {}, b[4] = {};
  for (int i = 0; i < p_.n_rotors; i++) {
    std::array<double, 4> row = mixer_row(p_, i);
    for (int r = 0; r < 4; r++) {
      b[r] += row[r] * s.rotor_speed[i];
      for (int c = 0; c < 4; c++)
        a[r][c] += row[r] * row[c];
    }
  }
  if (!solve4(a, b))   // a geometry that cannot make every axis: only the collective
    b[0] = s.rotor_speed[0], b[1] = b[2] = b[3] = 0;
  for (int j = 0; j < 4; j++)
    trim_[j] = std::isfinite(b[j]) ? b[j] : 0.0;
  started_ = true;
}

Command Law::update(const State &s)
{
  const double dt = p_.hold * p_.dt;
  const double sc = p_.degrees ? 1.0 / kDeg : 1.0;
  const double phi = s.euler[0], th = s.euler[1];
  const double p = s.rates[0], q = s.rates[1], r = s.rates[2];
  // the measured rate of each loop's quantity: climb rate, then the ZYX Euler rates
  const double ct = std::cos(th) != 0 ? std::cos(th) : 1e-9;
  const double rate[kLoops] = {
      -s.vel_o[2],
      (p + std::sin(phi) * std::tan(th) * q + std::cos(phi) * std::tan(th) * r) * sc,
      (std::cos(phi) * q - std::sin(phi) * r) * sc,
      ((std::sin(phi) * q + std::cos(phi) * r) / ct) * sc};
  const double meas[kLoops] = {s.altitude, phi * sc, th * sc, s.euler[2] * sc};
  Command c;
  if (!started_)
    take_trim(s);
  for (int i = 0; i < kLoops; i++) {
    const Gains &k = p_.gains[i];
    double e = p_.ref[i] * (i ? sc : 1.0) - meas[i];
    if (i == 3)   // yaw: the short way round
      e = std::remainder(e, 2 * kPi * sc);
    double integral = k.ti > 0 ? integ_[i] / k.ti : 0.0;
    double u = trim_[kLoopOutput[i]] + k.kc * (e + integral - k.td * rate[i]);
    double lim = std::fmin(std::fmax(u, k.u_min), k.u_max);
    // anti-windup: integrate only while the output is not held at a limit in the error's direction
    if (!(lim != u && ((u > lim) == (k.kc * e > 0))))
      integ_[i] += e * dt;
    c.u[kLoopOutput[i]] = std::isfinite(lim) ? lim : trim_[kLoopOutput[i]];
  }
  for (int i = 0; i < p_.n_rotors; i++) {
    std::array<double, 4> row = mixer_row(p_, i);
    double w = row[0] * c.u[0] + row[1] * c.u[1] + row[2] * c.u[2] + row[3] * c.u[3];
    double wc = std::isfinite(w) ? std::fmin(std::fmax(w, p_.omega_min), p_.omega_max) : p_.omega_min;
    c.clamped += wc != w;
    c.omega[i] = wc;
  }
  return c;
}

}  // namespace hxfdds
