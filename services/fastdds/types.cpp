// types.cpp: compiles the code fastddsgen generates from idl/hexsim.idl (hexsim.cxx,
// hexsimPubSubTypes.cxx, in the build directory).
//
// fastddsgen 2.3.0 writes the return types of array accessors defined outside the module's
// namespace with the bare constant (`std::array<double, MAX_ROTORS>& hexsim::VehicleState::
// rotor_speed()`), which does not compile; the module's names are made visible here instead of
// editing what it generates.
#include "hexsim.h"
#include "hexsimPubSubTypes.h"

using namespace hexsim;

#include "hexsim.cxx"
#include "hexsimPubSubTypes.cxx"
