// hexsim-controller-fastdds: a controller process on eProsima Fast DDS, in C++.
//
// It keeps the controller contract of docs/controllers.md exactly as the C controllers do
// through svc_peer, but shares none of their code: its types come from idl/hexsim.idl through
// fastddsgen, the scenario is read from RunParams with libfyaml, the law is law.cpp. So it shows
// that a controller written outside the project's C sources, on another DDS implementation,
// drops in with `hexsim run --controller-cmd`, and that the wire format interoperates.
//
// Participant "controller" of run ID (partition "hexsim.ID"): it reads RunParams and RunStatus,
// acknowledges on StepAck, reads VehicleState and answers each state k with ActuatorCommand k,
// held for controller.period steps. Threads: Fast DDS calls on_data_available on its receive
// thread, which answers the state at once, and the discovery and matching listeners on its
// discovery thread; the main thread watches the run every 100 ms.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "hexsimPubSubTypes.h"
#include "law.hpp"
#include "hx_install.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char *kProg = "hexsim-controller-fastdds";
constexpr double kNoteAge = 0.25;      // s, between two "present" acknowledgements that differ
constexpr double kLinger = 2.0;        // s, a failed controller waits this long for the clock to get why
constexpr int kDepthExtra = 8;         // stream writer history: W + 8 (docs/topics.md)
constexpr const char *kRoleTag = "hexsim:";  // an endpoint's user data: this, then its participant's name
enum { kExitOk = 0, kExitSetup = 1, kExitAbort = 2, kExitSignal = 3 };

volatile std::sig_atomic_t g_stop = 0;   // set by SIGINT / SIGTERM

void on_signal(int) { g_stop = 1; }

// monotonic time, s
double now()
{
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

void log(const std::string &msg) { std::fprintf(stderr, "%s: %s\n", kProg, msg.c_str()); }

[[noreturn]] void fatal(const std::string &msg)
{
  log("fatal: " + msg);
  std::exit(kExitSetup);
}

// the command line: the options every service takes (docs/protocol.md), plus the profile
// the shipped profile, found from this executable (installed prefix or build tree), or its name
std::string shipped_profile()
{
  char path[4096];
  return hx_install_find_data("config/fastdds-loopback.xml", path, sizeof path) == 0
             ? std::string(path)
             : std::string("config/fastdds-loopback.xml");
}

struct Options {
  std::string run_id = "default";  // run id, [A-Za-z0-9_.-]{1,63}
  int domain = 0;                  // DDS domain id
  std::string profile = shipped_profile();  // Fast DDS XML profile file
  double startup_timeout = 30;     // s, bound of every start-up wait
  bool quiet = false;              // no progress lines
};

void usage()
{
  std::printf(
      "usage: %s [--run-id ID] [--domain N] [--fastdds-profile FILE] [--startup-timeout S] [--quiet]\n"
      "A controller on eProsima Fast DDS (C++): the scenario's PID gains, derivative on the\n"
      "measured rates, around the trim of the first state. Run it with\n"
      "  hexsim run SCENARIO --controller-cmd \"%s\"\n"
      "  --fastdds-profile FILE  Fast DDS XML profile with participant profile \"hexsim_loopback\"\n"
      "                          (default: the shipped config/fastdds-loopback.xml)\n"
      "  --dds-config FILE       accepted and ignored (Cyclone DDS's configuration)\n",
      kProg, kProg);
}

// a run id as the C services accept it
bool valid_run_id(const std::string &id)
{
  return !id.empty() && id.size() <= 63 &&
         std::all_of(id.begin(), id.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
         });
}

// parse argv; 0 to run, 1 after --help, -1 after an error message
int parse(int argc, char **argv, Options &o)
{
  for (int i = 1; i < argc; i++) {
    std::string a = argv[i];
    auto value = [&](void) -> const char * { return i + 1 < argc ? argv[++i] : nullptr; };
    const char *v = nullptr;
    if (a == "-h" || a == "--help") {
      usage();
      return 1;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--run-id" || a == "--domain" || a == "--fastdds-profile" ||
               a == "--startup-timeout" || a == "--dds-config") {
      if (!(v = value())) {
        log(a + " needs a value");
        return -1;
      }
      if (a == "--run-id")
        o.run_id = v;
      else if (a == "--domain")
        o.domain = std::atoi(v);
      else if (a == "--fastdds-profile")
        o.profile = v;
      else if (a == "--startup-timeout")
        o.startup_timeout = std::atof(v);
    } else {
      log("unknown option " + a + " (try --help)");
      return -1;
    }
  }
  if (!valid_run_id(o.run_id)) {
    log("--run-id must be [A-Za-z0-9_.-]{1,63}");
    return -1;
  }
  return 0;
}

// the two QoS classes of docs/topics.md
enum class Qos { State, Stream };

// the user data of the endpoints of participant role, "hexsim:plant": a start-up barrier counts
// only the run's own peers among its matches (docs/protocol.md, Start-up barrier)
std::string role_tag(const std::string &role) { return kRoleTag + role; }

// every endpoint of this controller says whose it is, "hexsim:controller"
std::vector<eprosima::fastrtps::rtps::octet> own_tag()
{
  static const std::string tag = role_tag("controller");
  return std::vector<eprosima::fastrtps::rtps::octet>(tag.begin(), tag.end());
}

fdds::DataReaderQos reader_qos(Qos cls)
{
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = Duration_t(10, 0);
  if (cls == Qos::State) {
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = Duration_t(2, 0);
  } else {
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  }
  // RunParams carries the scenario, an unbounded string: samples grow as they need
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  q.data_sharing().off();
  q.user_data().data_vec(own_tag());
  return q;
}

fdds::DataWriterQos writer_qos(Qos cls, int depth)
{
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = Duration_t(10, 0);
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  if (cls == Qos::State) {
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    q.history().depth = 1;
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = Duration_t(2, 0);
    q.liveliness().announcement_period = Duration_t(0, 500000000);
  } else {
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().depth = depth;
  }
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  q.data_sharing().off();
  q.user_data().data_vec(own_tag());
  return q;
}

// copy a std::string into a bounded IDL string (the generated setters take std::string)
std::string bounded(const std::string &s, size_t max) { return s.substr(0, max); }

class Controller;

// calls Controller::on_state for every VehicleState that arrives, Controller::on_matched for every
// VehicleState writer matched or lost
class StateListener : public fdds::DataReaderListener {
public:
  explicit StateListener(Controller &c) : c_(c) {}
  void on_data_available(fdds::DataReader *rd) override;
  void on_subscription_matched(fdds::DataReader *rd, const fdds::SubscriptionMatchedStatus &st) override;

private:
  Controller &c_;
};

// calls Controller::on_matched for every ActuatorCommand reader matched or lost
class CommandListener : public fdds::DataWriterListener {
public:
  explicit CommandListener(Controller &c) : c_(c) {}
  void on_publication_matched(fdds::DataWriter *wr, const fdds::PublicationMatchedStatus &st) override;

private:
  Controller &c_;
};

// calls Controller::on_discovered for every remote reader and writer of the domain discovered,
// changed or removed: Fast DDS 2.9 cannot list a writer's matched readers with their user data
// (get_matched_subscription_data is unsupported), so the controller keeps the user data by GUID
class DiscoveryListener : public fdds::DomainParticipantListener {
public:
  explicit DiscoveryListener(Controller &c) : c_(c) {}
  void on_subscriber_discovery(fdds::DomainParticipant *pp,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo &&info) override;
  void on_publisher_discovery(fdds::DomainParticipant *pp,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo &&info) override;

private:
  Controller &c_;
};

// the controller: the protocol side (as svc_peer) and the law
class Controller {
public:
  explicit Controller(const Options &o) : o_(o), listener_(*this), cmd_listener_(*this), discovery_(*this) {}
  ~Controller();
  void setup_participant();
  void join_launch(unsigned long long instance);
  int get_params();
  int get_ready();
  int run();
  void finish();
  void on_state(fdds::DataReader *rd);
  void on_matched(bool cmd, const fdds::InstanceHandle_t &remote, int change);
  void on_discovered(const GUID_t &guid, const fdds::UserDataQosPolicy &user_data, bool removed);
  int exit_setup() const;

private:
  fdds::Topic *topic(fdds::TypeSupport ts, const char *name);
  fdds::DataReader *reader(fdds::Topic *t, Qos cls, fdds::DataReaderListener *l);
  fdds::DataWriter *writer(fdds::Topic *t, Qos cls, int depth, fdds::DataWriterListener *l);
  void ack(long long step, const std::string &error, const std::string &waiting);
  void fail(const std::string &why);
  void done(long long k);
  bool take_params(const hexsim::RunParams &rp, std::string &err);
  bool has_peer(const std::string &role) const;
  bool matched_role(const std::set<GUID_t> &remote, const std::string &role) const;
  int look();
  void watch_status();
  void clock_left(const char *how);
  static int matched(fdds::DataReader *rd);
  static int matched(fdds::DataWriter *wr);

  const Options o_;
  StateListener listener_;
  CommandListener cmd_listener_;
  DiscoveryListener discovery_;
  std::mutex lock_;                  // guards everything below (the listeners run on Fast DDS's threads)
  fdds::DomainParticipant *pp_ = nullptr;
  fdds::Publisher *pub_ = nullptr;     // partition "hexsim.<run_id>"
  fdds::Subscriber *sub_ = nullptr;    // the same partition
  fdds::DataReader *rd_params_ = nullptr, *rd_status_ = nullptr, *rd_state_ = nullptr;
  fdds::DataWriter *wr_ack_ = nullptr, *wr_cmd_ = nullptr;

  hxfdds::Params params_;            // what the law needs, from RunParams.scenario
  std::unique_ptr<hxfdds::Law> law_;
  long long steps_ = 1;              // N
  int window_ = 1;                   // W
  int ack_every_ = 1;                // steps between acknowledgements
  double timeout_ = 15;              // s, without progress before giving up
  std::vector<std::string> peers_;   // the run's gating participants

  long long next_ = 0;               // step of the next state expected
  long long done_ = -1;              // every step <= done_ is done
  long long acked_ = -2;             // last step acknowledged (-2: not ready)
  int state_ = hexsim::RUN_WAITING;  // RunStatus.state as last seen
  long long run_step_ = -1;          // RunStatus.step as last seen
  std::string reason_;               // why the run ended, or why this controller gave up
  bool failed_ = false, clock_gone_ = false, was_ready_ = false, finished_ = false;
  bool saw_clock_ = false;           // the RunStatus reader matched the clock once
  double last_progress_ = 0;         // monotonic s of the last step done or run progress seen

  // the start-up barrier's books: whom the stream endpoints matched, and whose those are
  std::set<GUID_t> cmd_matched_;     // remote readers the ActuatorCommand writer has matched
  std::set<GUID_t> state_matched_;   // remote writers the VehicleState reader has matched
  std::map<GUID_t, std::string> user_data_;  // user data of every remote endpoint discovered
};

void StateListener::on_data_available(fdds::DataReader *rd) { c_.on_state(rd); }

void StateListener::on_subscription_matched(fdds::DataReader *, const fdds::SubscriptionMatchedStatus &st)
{
  c_.on_matched(false, st.last_publication_handle, st.current_count_change);
}

void CommandListener::on_publication_matched(fdds::DataWriter *, const fdds::PublicationMatchedStatus &st)
{
  c_.on_matched(true, st.last_subscription_handle, st.current_count_change);
}

void DiscoveryListener::on_subscriber_discovery(fdds::DomainParticipant *,
                                                eprosima::fastrtps::rtps::ReaderDiscoveryInfo &&info)
{
  c_.on_discovered(info.info.guid(), info.info.m_qos.m_userData,
                   info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::REMOVED_READER);
}

void DiscoveryListener::on_publisher_discovery(fdds::DomainParticipant *,
                                               eprosima::fastrtps::rtps::WriterDiscoveryInfo &&info)
{
  c_.on_discovered(info.info.guid(), info.info.m_qos.m_userData,
                   info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER);
}

Controller::~Controller()
{
  if (pp_) {
    pp_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(pp_);
  }
}

void Controller::setup_participant()
{
  auto *f = fdds::DomainParticipantFactory::get_instance();
  if (f->load_XML_profiles_file(o_.profile) != ReturnCode_t::RETCODE_OK)
    fatal("cannot load the Fast DDS profile " + o_.profile);
  // only this profile's transports: a participant made without it would use every interface.
  // Its listener takes the discovery callbacks only (no status: with one, it would take every
  // reader's data as on_data_on_readers, before the readers' own listeners)
  pp_ = f->create_participant_with_profile(o_.domain, "hexsim_loopback", &discovery_,
                                           fdds::StatusMask::none());
  if (!pp_)
    fatal("no participant on domain " + std::to_string(o_.domain) + " with profile hexsim_loopback of " +
          o_.profile);
  fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
  pq.partition().push_back(("hexsim." + o_.run_id).c_str());
  sq.partition().push_back(("hexsim." + o_.run_id).c_str());
  pub_ = pp_->create_publisher(pq);
  sub_ = pp_->create_subscriber(sq);
  if (!pub_ || !sub_)
    fatal("cannot create the publisher or the subscriber of partition hexsim." + o_.run_id);
  // RunParams alone in hexsim.<run_id>: the rest once it names the launch (join_launch)
  rd_params_ = reader(topic(fdds::TypeSupport(new hexsim::RunParamsPubSubType()), "hexsim_RunParams"),
                      Qos::State, nullptr);
}

// the launch RunParams named: every other endpoint in its partition hexsim.<run_id>.<instance>
void Controller::join_launch(unsigned long long instance)
{
  char hex[17];
  snprintf(hex, sizeof hex, "%016llx", instance);
  const std::string part = "hexsim." + o_.run_id + "." + hex;
  fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
  pq.partition().push_back(part.c_str());
  sq.partition().push_back(part.c_str());
  pub_ = pp_->create_publisher(pq);
  sub_ = pp_->create_subscriber(sq);
  if (!pub_ || !sub_)
    fatal("cannot create the publisher or the subscriber of partition " + part);
  rd_status_ = reader(topic(fdds::TypeSupport(new hexsim::RunStatusPubSubType()), "hexsim_RunStatus"),
                      Qos::State, nullptr);
  wr_ack_ = writer(topic(fdds::TypeSupport(new hexsim::StepAckPubSubType()), "hexsim_StepAck_controller"),
                   Qos::State, 1, nullptr);
}

fdds::Topic *Controller::topic(fdds::TypeSupport ts, const char *name)
{
  // the type name is the IDL's scoped name, "hexsim::VehicleState", as Cyclone's
  if (ts.register_type(pp_) != ReturnCode_t::RETCODE_OK)
    fatal("cannot register type " + ts.get_type_name());
  fdds::Topic *t = pp_->create_topic(name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t)
    fatal(std::string("cannot create topic ") + name);
  return t;
}

fdds::DataReader *Controller::reader(fdds::Topic *t, Qos cls, fdds::DataReaderListener *l)
{
  fdds::DataReader *rd = sub_->create_datareader(t, reader_qos(cls), l);
  if (!rd)
    fatal("cannot create the reader of " + t->get_name());
  return rd;
}

fdds::DataWriter *Controller::writer(fdds::Topic *t, Qos cls, int depth, fdds::DataWriterListener *l)
{
  fdds::DataWriter *wr = pub_->create_datawriter(t, writer_qos(cls, depth), l);
  if (!wr)
    fatal("cannot create the writer of " + t->get_name());
  return wr;
}

// write one acknowledgement (lock held)
void Controller::ack(long long step, const std::string &error, const std::string &waiting)
{
  hexsim::StepAck a;
  a.run_id(o_.run_id);
  a.participant("controller");
  a.step(step);
  a.error(bounded(error, 191));
  a.waiting_on(bounded(waiting, 31));
  if (!wr_ack_->write(&a) && !failed_) {
    failed_ = true;
    reason_ = "writing StepAck failed";
  }
  acked_ = step;
}

// give up: say why to the clock (lock held)
void Controller::fail(const std::string &why)
{
  if (failed_)
    return;
  reason_ = why;
  log("error: " + why);
  ack(done_, why, "");
  failed_ = true;
}

// every step <= k is done; acknowledge every ack_every steps and at the end (lock held)
void Controller::done(long long k)
{
  done_ = k;
  last_progress_ = now();
  if (k >= steps_ - 1)
    finished_ = true;
  if (k - acked_ >= ack_every_ || finished_)
    ack(k, "", "");
}

bool Controller::has_peer(const std::string &role) const
{
  return std::find(peers_.begin(), peers_.end(), role) != peers_.end();
}

// true if one of the remote endpoints matched carries participant role's tag (lock held). The
// match count is not enough: any reader in the partition (a monitoring tool, a stranger) counts
// in a writer's matches, and a writer that took it for the plant's would be "ready" before it
// knows the plant's reader; the command it writes then never reaches the plant (volatile), and
// the run stalls at step 0
bool Controller::matched_role(const std::set<GUID_t> &remote, const std::string &role) const
{
  const std::string want = role_tag(role);
  return std::any_of(remote.begin(), remote.end(), [&](const GUID_t &g) {
    auto it = user_data_.find(g);
    return it != user_data_.end() && it->second == want;
  });
}

// a remote endpoint of a stream endpoint matched (change > 0) or lost (change < 0); Fast DDS's
// discovery thread. Its handle is made from its GUID
void Controller::on_matched(bool cmd, const fdds::InstanceHandle_t &remote, int change)
{
  std::lock_guard<std::mutex> g(lock_);
  std::set<GUID_t> &books = cmd ? cmd_matched_ : state_matched_;
  const GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(remote);
  if (change > 0)
    books.insert(guid);
  else if (change < 0)
    books.erase(guid);
}

// a remote endpoint discovered, changed or removed: keep its user data (Fast DDS's discovery thread)
void Controller::on_discovered(const GUID_t &guid, const fdds::UserDataQosPolicy &user_data, bool removed)
{
  std::lock_guard<std::mutex> g(lock_);
  if (removed) {
    user_data_.erase(guid);
    return;
  }
  const std::vector<eprosima::fastrtps::rtps::octet> &v = user_data.data_vec();
  user_data_[guid] = std::string(v.begin(), v.end());
}

// copy what this controller needs out of RunParams; false with the reason in err
bool Controller::take_params(const hexsim::RunParams &rp, std::string &err)
{
  if (rp.protocol() != hexsim::PROTOCOL_VERSION) {
    err = "RunParams speak protocol " + std::to_string(rp.protocol()) + ", this service " +
          std::to_string(hexsim::PROTOCOL_VERSION);
    return false;
  }
  if (rp.steps() < 1 || rp.window() < 1 || rp.ack_every() < 1) {
    err = "RunParams out of range";
    return false;
  }
  if (!hxfdds::read_params(rp.scenario(), params_, err))
    return false;
  steps_ = rp.steps();
  window_ = rp.window();
  ack_every_ = rp.ack_every();
  timeout_ = rp.timeout();
  peers_.clear();
  for (const auto &n : rp.participants())
    peers_.push_back(n.to_string());
  law_.reset(new hxfdds::Law(params_));
  return true;
}

int Controller::get_params()
{
  const double t_end = now() + o_.startup_timeout;
  while (!g_stop && now() < t_end) {
    hexsim::RunParams rp;
    fdds::SampleInfo info;
    watch_status();
    {
      std::lock_guard<std::mutex> g(lock_);
      if (state_ == hexsim::RUN_ABORTED || clock_gone_) {
        log("run " + o_.run_id + " aborted before it started: " + reason_);
        return -1;
      }
    }
    if (rd_params_->take_next_sample(&rp, &info) != ReturnCode_t::RETCODE_OK) {
      rd_params_->wait_for_unread_message(Duration_t(0, 100000000));
      continue;
    }
    if (!info.valid_data || rp.run_id().to_string() != o_.run_id || rp.instance() == 0)
      continue;
    join_launch(rp.instance());
    std::string err;
    std::lock_guard<std::mutex> g(lock_);
    if (!take_params(rp, err)) {
      // the clock waits for us: tell it why at once, not at the start-up timeout
      fail(err);
      return -1;
    }
    if (!o_.quiet)
      log("run " + o_.run_id + ": scenario " + rp.scenario_name().to_string() + ", " + std::to_string(steps_) +
          " steps, controller every " + std::to_string(params_.hold) + " steps, window " +
          std::to_string(window_));
    return 0;
  }
  log(std::string("fatal: ") + (g_stop ? "interrupted" : "start-up") + ": no run parameters for run \"" +
      o_.run_id + "\" within " + std::to_string(o_.startup_timeout) + " s");
  return -1;
}

// the current match count (not for the stream endpoints: reading the status clears the change
// their listeners take)
int Controller::matched(fdds::DataReader *rd)
{
  fdds::SubscriptionMatchedStatus st;
  return rd->get_subscription_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : -1;
}

int Controller::matched(fdds::DataWriter *wr)
{
  fdds::PublicationMatchedStatus st;
  return wr->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK ? st.current_count : -1;
}

// the data endpoints, matched with the plant's own both ways before "ready" (the start-up barrier)
int Controller::get_ready()
{
  wr_cmd_ = writer(topic(fdds::TypeSupport(new hexsim::ActuatorCommandPubSubType()), "hexsim_ActuatorCommand"),
                   Qos::Stream, window_ + kDepthExtra, &cmd_listener_);
  rd_state_ = reader(topic(fdds::TypeSupport(new hexsim::VehicleStatePubSubType()), "hexsim_VehicleState"),
                     Qos::Stream, &listener_);
  const bool need = has_peer("plant");
  const double t_end = now() + o_.startup_timeout;
  double t_sent = 0;
  std::string sent;
  while (!g_stop) {
    watch_status();
    {
      std::lock_guard<std::mutex> g(lock_);
      if (state_ == hexsim::RUN_ABORTED || clock_gone_) {
        log("run " + o_.run_id + " aborted before it started: " + reason_);
        return -1;
      }
      bool ok_cmd = !need || matched_role(cmd_matched_, "plant");
      bool ok_state = !need || matched_role(state_matched_, "plant");
      if (ok_cmd && ok_state) {
        was_ready_ = true;
        last_progress_ = now();
        ack(-1, "", "");
        return 0;
      }
      if (now() > t_end) {
        fail(std::string("start-up: ") + (ok_cmd ? "VehicleState reader" : "ActuatorCommand writer") +
             " matched 0 of 1 peers (plant) within " + std::to_string(o_.startup_timeout) + " s");
        return -1;
      }
      // "present": at once, then whenever whom it waits for changes, at most every kNoteAge
      const std::string waiting = "plant";
      if (t_sent == 0 || (waiting != sent && now() - t_sent >= kNoteAge)) {
        ack(hexsim::ACK_PRESENT, "", waiting);
        sent = waiting;
        t_sent = now();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return -1;
}

// answer every VehicleState that arrived, in order (Fast DDS's receive thread)
void Controller::on_state(fdds::DataReader *rd)
{
  std::lock_guard<std::mutex> g(lock_);
  hexsim::VehicleState s;
  fdds::SampleInfo info;
  while (rd->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || failed_ || !law_ || state_ == hexsim::RUN_COMPLETED ||
        state_ == hexsim::RUN_ABORTED)
      continue;
    if (s.run_id().to_string() != o_.run_id) {
      fail("VehicleState sample of run \"" + s.run_id().to_string() + "\" seen in run \"" + o_.run_id + "\"");
      return;
    }
    if (s.step() != next_) {
      fail("VehicleState: got step " + std::to_string(s.step()) + ", expected " + std::to_string(next_));
      return;
    }
    hxfdds::State st;
    st.step = s.step();
    st.t = s.t();
    st.altitude = s.altitude();
    st.vel_o = s.vel_o();
    st.euler = s.euler();
    st.rates = s.rates();
    st.rotor_speed = s.rotor_speed();
    hxfdds::Command c = law_->update(st);
    hexsim::ActuatorCommand cmd;
    cmd.run_id(o_.run_id);
    cmd.step(s.step());
    cmd.t(s.t());
    cmd.hold_steps(params_.hold);
    cmd.n_rotors(params_.n_rotors);
    cmd.omega(c.omega);
    cmd.u(c.u);
    cmd.clamped(c.clamped);
    if (!wr_cmd_->write(&cmd)) {
      fail("writing ActuatorCommand " + std::to_string(s.step()));
      return;
    }
    next_ = s.step() + params_.hold;
    // every step before the next state is done: there is nothing to do for them
    long long d = std::min(next_ - 1, steps_ - 1);
    if (d > done_)
      done(d);
  }
}

// take what RunStatus says: state, progress, an abort's reason, the clock's departure
void Controller::watch_status()
{
  hexsim::RunStatus s;
  fdds::SampleInfo info;
  if (!rd_status_)   // the launch is not known yet
    return;
  int m = matched(rd_status_);
  std::lock_guard<std::mutex> g(lock_);
  while (rd_status_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {
      if (info.instance_state != fdds::ALIVE_INSTANCE_STATE)
        clock_left("left or lost liveliness");
      continue;
    }
    if (s.run_id().to_string() != o_.run_id || state_ == hexsim::RUN_COMPLETED || state_ == hexsim::RUN_ABORTED)
      continue;
    state_ = static_cast<int>(s.state());
    if (s.step() > run_step_) {   // the run moving on counts as progress
      run_step_ = s.step();
      last_progress_ = now();
    }
    if (state_ == hexsim::RUN_ABORTED)
      reason_ = s.reason().to_string();
  }
  saw_clock_ = saw_clock_ || m > 0;
  if (saw_clock_ && m == 0)
    clock_left("left");
}

// the clock's RunStatus writer left or lost its liveliness. Before the run starts it may come
// back, as with the Cyclone services (a lease run out on a loaded host while every process
// discovers every other, or this process stopped for longer than the lease): wait for it within
// the bound on progress; once the run is under way the clock is gone (lock held)
void Controller::clock_left(const char *how)
{
  if (clock_gone_ || state_ == hexsim::RUN_COMPLETED || state_ == hexsim::RUN_ABORTED)
    return;
  if (state_ == hexsim::RUN_WAITING) {
    if (saw_clock_ && !o_.quiet)
      log("run " + o_.run_id + ": the clock's RunStatus writer " + how +
          " before the run started: waiting for it within the start-up bound");
    saw_clock_ = false;   // said once; its return matches anew
    return;
  }
  clock_gone_ = true;
  fail(std::string("the clock is gone (its RunStatus writer ") + how + ")");
}

// one look at the run from the main loop; an exit code, or -1 to go on (lock held)
int Controller::look()
{
  if (g_stop) {
    fail("interrupted by a signal");
    return kExitSignal;
  }
  if (failed_)
    return kExitAbort;
  if (state_ == hexsim::RUN_ABORTED) {
    log("run " + o_.run_id + " aborted: " + reason_);
    return kExitAbort;
  }
  if (state_ == hexsim::RUN_COMPLETED)
    return finished_ ? kExitOk : kExitAbort;
  if (now() - last_progress_ > timeout_) {
    fail("no progress for " + std::to_string(timeout_) + " s (done through step " + std::to_string(done_) +
         ", waiting for data)");
    return kExitAbort;
  }
  return -1;
}

int Controller::run()
{
  int code = -1;
  while (code < 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    watch_status();
    std::lock_guard<std::mutex> g(lock_);
    code = look();
  }
  return code;
}

int Controller::exit_setup() const
{
  if (g_stop)
    return kExitSignal;
  return state_ == hexsim::RUN_ABORTED || clock_gone_ ? kExitAbort : kExitSetup;
}

// after a failure, wait (bounded) until the clock has the reason; then leave, so that the clock
// sees this controller go at once (not when its lease runs out)
void Controller::finish()
{
  bool needed, gone;
  {
    std::lock_guard<std::mutex> g(lock_);
    needed = failed_ && !clock_gone_ && state_ != hexsim::RUN_ABORTED && state_ != hexsim::RUN_COMPLETED;
    gone = clock_gone_;
  }
  if (!wr_ack_)   // never joined a launch
    return;
  if (needed) {
    const double t_end = now() + kLinger;
    while (!was_ready_ && matched(wr_ack_) < 1 && now() < t_end)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (matched(wr_ack_) >= 1)
      wr_ack_->wait_for_acknowledgments(Duration_t(kLinger));
  }
  if (gone || acked_ < -1)
    return;
  // Not unregister_instance: Fast DDS 2.9 sends an unregistration with only the key's MD5 hash
  // (the key, run_id + participant, is longer than 16 bytes) and no serialized key, which
  // Cyclone cannot map back to the instance ("keyhash is MD5 and can't be converted to key
  // value") and drops. Deleting the writer is announced by its GUID (discovery), which Cyclone
  // does understand: the instance then has no writer, and the clock sees this controller leave.
  pub_->delete_datawriter(wr_ack_);
  wr_ack_ = nullptr;
}

}  // namespace

int main(int argc, char **argv)
{
  Options o;
  int r = parse(argc, argv, o);
  if (r)
    return r > 0 ? kExitOk : kExitSetup;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Controller c(o);
  c.setup_participant();
  if (c.get_params() < 0 || c.get_ready() < 0)
    r = c.exit_setup();
  else
    r = c.run();
  c.finish();
  return r;
}
