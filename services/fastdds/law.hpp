// law.hpp: what the Fast DDS controller needs from the run's scenario, and its control law.
//
// Pure C++ (no DDS): the scenario comes as the flattened YAML text of RunParams.scenario
// (read here with libfyaml, not with the project's C scenario loader), the state as the
// fields of VehicleState the law uses. Units SI, angles in radians inside; frames as in
// docs/model.md §1 (W NED, B FRD).
#ifndef HEXSIM_FASTDDS_LAW_HPP
#define HEXSIM_FASTDDS_LAW_HPP

#include <array>
#include <string>

namespace hxfdds {

constexpr int kMaxRotors = 8;   // = hexsim::MAX_ROTORS
constexpr int kLoops = 4;       // loops, in the order altitude, roll, pitch, yaw (they drive u_T, u_r, u_p, u_y)

// one loop's gains, the scenario's controller.<loop> (ideal PID form)
struct Gains {
  double kc = 0;      // rad/s of virtual input per m (altitude) or per deg / rad (attitude)
  double ti = 0;      // s, integral time (<= 0: no integral action)
  double td = 0;      // s, derivative time
  double u_min = -1e300;  // rad/s, lower limit of this virtual input
  double u_max = 1e300;   // rad/s, upper limit
};

// what the law needs from the scenario
struct Params {
  int hold = 1;                              // base steps a command holds for (controller.period)
  double dt = 0;                             // s, base step (run.dt)
  int n_rotors = 0;                          // rotors
  std::array<double, kMaxRotors> angle{};    // rad, rotor i's arm from +x_B toward +y_B
  std::array<double, kMaxRotors> spin{};     // +1 / -1
  double omega_min = 0, omega_max = 0;       // rad/s, rotor speed limits
  bool degrees = false;                      // attitude errors enter the gains in degrees
  std::array<Gains, kLoops> gains;           // altitude, roll, pitch, yaw
  std::array<double, kLoops> ref{};          // constant references: m, rad, rad, rad
};

// the fields of one VehicleState the law reads
struct State {
  long long step = 0;                        // k
  double t = 0;                              // s, t_k
  double altitude = 0;                       // m, -z of O
  std::array<double, 3> vel_o{};             // m/s, velocity of O in W
  std::array<double, 3> euler{};             // rad, roll, pitch, yaw
  std::array<double, 3> rates{};             // rad/s, body rates p, q, r in B
  std::array<double, kMaxRotors> rotor_speed{};  // rad/s
};

// one command: what ActuatorCommand carries besides run id, step, t and hold
struct Command {
  std::array<double, 4> u{};                 // rad/s, virtual inputs (u_T, u_p, u_r, u_y)
  std::array<double, kMaxRotors> omega{};    // rad/s, rotor speed commands, clamped
  int clamped = 0;                           // rotors clamped to their limits
};

// read Params from the flattened scenario text; true, or false with the reason in err
bool read_params(const std::string &yaml, Params &p, std::string &err);

// The law: per loop, PID with the derivative on the measurement (the climb rate, and the
// Euler rates from the gyro's body rates) rather than on the error, around a feed-forward
// trim: the virtual inputs that reproduce the rotor speeds of the first state by least
// squares through the mixer (the hover trim when the scenario starts trimmed).
class Law {
public:
  // a law for these parameters, not started
  explicit Law(const Params &p) : p_(p) {}
  // the command for state s (the first call takes the trim from it)
  Command update(const State &s);

private:
  // the trim from the first state's rotor speeds
  void take_trim(const State &s);
  const Params p_;
  bool started_ = false;
  std::array<double, 4> trim_{};             // rad/s, feed-forward virtual inputs
  std::array<double, kLoops> integ_{};       // integrals of the errors (m s, or deg s / rad s)
};

}  // namespace hxfdds

#endif
