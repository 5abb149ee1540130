// c10d TCPStore + ProcessGroupGloo behind ProcessGroup (process_group.hpp). The only file that
// includes c10d's Gloo header: it is compiled with USE_C10D_GLOO (sdk/CMakeLists.txt).
#include "vtla/train/process_group.hpp"

#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <ATen/ATen.h>

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "vtla/core/error.hpp"

namespace vtla::train {

namespace {

const char* kWhere = "distributed training";

std::chrono::milliseconds ms(double seconds) { return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000.0)); }

// One line of an exception from c10d or Gloo (c10::Error carries a backtrace after the message).
std::string message_of(const std::exception& e) {
  const auto* c = dynamic_cast<const c10::Error*>(&e);
  std::string s = c ? c->what_without_backtrace() : e.what();
  s = s.substr(0, s.find('\n'));
  // Gloo prefixes its messages with a source position "[/path/pair.cc:598] ": keep what follows.
  if (!s.empty() && s.front() == '[') {
    const size_t close = s.find("] ");
    if (close != std::string::npos) s = s.substr(close + 2);
  }
  return s;
}

// The local address this host uses to reach `host` (a UDP connect sends nothing): the address
// Gloo must listen on so that the other machines can reach it. Empty when it cannot be found.
std::string local_address_towards(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0 || !res) return "";
  std::string out;
  for (addrinfo* a = res; a && out.empty(); a = a->ai_next) {
    const int fd = ::socket(a->ai_family, SOCK_DGRAM, 0);
    if (fd < 0) continue;
    sockaddr_storage local{};
    socklen_t len = sizeof local;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0 && ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) == 0) {
      char buf[INET6_ADDRSTRLEN] = {};
      const void* src = local.ss_family == AF_INET ? static_cast<const void*>(&reinterpret_cast<sockaddr_in*>(&local)->sin_addr)
                                                   : static_cast<const void*>(&reinterpret_cast<sockaddr_in6*>(&local)->sin6_addr);
      if (::inet_ntop(local.ss_family, src, buf, sizeof buf)) out = buf;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  return out;
}

// c10d logs its socket errors through glog as well as throwing them: quiet while joining, so the
// Error says it once (and glog's "Logging before InitGoogleLogging" notice stays away).
class QuietGlog {
 public:
  QuietGlog() : saved_(FLAGS_minloglevel) { FLAGS_minloglevel = google::GLOG_FATAL; }
  ~QuietGlog() { FLAGS_minloglevel = saved_; }
  QuietGlog(const QuietGlog&) = delete;
  QuietGlog& operator=(const QuietGlog&) = delete;

 private:
  int saved_;
};

}  // namespace

struct ProcessGroup::Impl {
  DistributedOptions opt;
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> pg;
  bool broken = false;

  std::string who() const { return "rank " + std::to_string(opt.rank) + " of " + std::to_string(opt.world); }

  void check_usable(const std::string& what) const {
    if (broken) throw Error(kWhere, who() + ": " + what + ": an earlier collective failed; the group is not usable");
  }

  [[noreturn]] void fail(const std::string& what, const std::exception& e) {
    broken = true;
    throw Error(kWhere, who() + ": " + what + " failed: " + message_of(e) +
                            " (another rank exited or stalled; collectives wait at most " + std::to_string(static_cast<int>(opt.timeout_s)) +
                            " s, --dist-timeout)");
  }

  void wait_all(std::vector<c10::intrusive_ptr<c10d::Work>>& works, const std::string& what) {
    try {
      for (auto& w : works) w->wait();
    } catch (const std::exception& e) {
      fail(what, e);
    }
  }
};

ProcessGroup::ProcessGroup(const DistributedOptions& o) : impl_(std::make_unique<Impl>()) {
  impl_->opt = o;
  if (o.world < 1 || o.rank < 0 || o.rank >= o.world)
    throw Error(kWhere, "rank " + std::to_string(o.rank) + " is not in a world of " + std::to_string(o.world));
  if (!(o.timeout_s > 0)) throw Error(kWhere, "the timeout must be > 0 s (--dist-timeout " + std::to_string(o.timeout_s) + ")");
  const std::string at = o.master_addr + ":" + std::to_string(o.master_port);
  const std::string rendezvous = impl_->who() + ": the rendezvous at " + at + " failed within " +
                                 std::to_string(static_cast<int>(o.timeout_s)) + " s";
  const std::string hint = o.rank == 0 ? " (did every rank start?)" : " (is rank 0 running, and is MASTER_ADDR:MASTER_PORT right?)";
  QuietGlog quiet;
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<uint16_t>(o.master_port);
    so.isServer = o.rank == 0 && !o.agent_store;
    so.numWorkers = static_cast<size_t>(o.world);
    so.waitWorkers = false;  // counted below: c10d's own wait gives up silently
    so.timeout = ms(o.timeout_s);
    impl_->store = c10::make_intrusive<c10d::TCPStore>(o.master_addr, so);
    // As torch.distributed does under torchrun's agent store: this attempt's keys only.
    if (o.agent_store)
      impl_->store = c10::make_intrusive<c10d::PrefixStore>("/worker/attempt_" + std::to_string(o.restart_count), impl_->store);
  } catch (const std::exception& e) {
    throw Error(kWhere, rendezvous + ": " + message_of(e) + hint);
  }
  // Every rank counts itself in, then waits until all have: a missing rank is named by count.
  try {
    const std::string joined = "vtla/joined";
    int64_t n = impl_->store->add(joined, 1);
    const auto deadline = std::chrono::steady_clock::now() + ms(o.timeout_s);
    while (n < o.world && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      n = impl_->store->add(joined, 0);
    }
    if (n < o.world)
      throw Error(kWhere, rendezvous + ": only " + std::to_string(n) + " of " + std::to_string(o.world) + " ranks arrived" + hint);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(kWhere, rendezvous + ": " + message_of(e) + hint);
  }
  try {
    auto options = c10d::ProcessGroupGloo::Options::create(ms(o.timeout_s));
    if (const char* ifname = std::getenv("GLOO_SOCKET_IFNAME"); ifname && *ifname) {
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(ifname));
    } else {
      const std::string local = local_address_towards(o.master_addr, o.master_port);
      options->devices.push_back(local.empty() ? c10d::ProcessGroupGloo::createDefaultDevice()
                                               : c10d::ProcessGroupGloo::createDeviceForHostname(local));
    }
    options->threads = 2;
    impl_->pg = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, o.rank, o.world, options);
  } catch (const std::exception& e) {
    throw Error(kWhere, rendezvous + " while connecting the Gloo group: " + message_of(e) + hint);
  }
}

ProcessGroup::~ProcessGroup() {
  // A group whose collective failed may have threads blocked on a dead peer: tearing it down could
  // wait for them, so it is left to the process's exit.
  if (impl_ && impl_->broken) {
    impl_->pg.release();
    impl_->store.release();
  }
}

int ProcessGroup::rank() const noexcept { return impl_->opt.rank; }
int ProcessGroup::world() const noexcept { return impl_->opt.world; }

void ProcessGroup::allreduce_sum(std::vector<torch::Tensor>& tensors, const std::string& what) {
  impl_->check_usable(what);
  std::vector<c10::intrusive_ptr<c10d::Work>> works;
  try {
    for (torch::Tensor& t : tensors) {
      std::vector<at::Tensor> one{t};
      works.push_back(impl_->pg->allreduce(one));  // c10d's default op: SUM
    }
  } catch (const std::exception& e) {
    impl_->fail(what, e);
  }
  impl_->wait_all(works, what);
}

double ProcessGroup::allreduce_sum(double value, const std::string& what) {
  std::vector<torch::Tensor> t{at::full({1}, value, at::kDouble)};
  allreduce_sum(t, what);
  return t[0].item<double>();
}

void ProcessGroup::broadcast_from_rank0(const std::vector<torch::Tensor>& tensors, const std::string& what) {
  impl_->check_usable(what);
  at::NoGradGuard no_grad;
  // Every tensor as bytes, packed into buckets of at most bucket_mb: one broadcast per bucket.
  const int64_t cap = std::max<int64_t>(1, static_cast<int64_t>(impl_->opt.bucket_mb * 1024 * 1024));
  std::vector<torch::Tensor> dense, bytes;  // a non-contiguous tensor travels as a copy
  for (const torch::Tensor& t : tensors) {
    dense.push_back(t.is_contiguous() ? t.detach() : t.detach().contiguous());
    bytes.push_back(dense.back().reshape({-1}).view(at::kByte));
  }
  size_t i = 0;
  while (i < bytes.size()) {
    size_t j = i;
    int64_t n = 0;
    while (j < bytes.size() && (j == i || n + bytes[j].numel() <= cap)) n += bytes[j++].numel();
    torch::Tensor flat = at::cat(std::vector<torch::Tensor>(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                                                               bytes.begin() + static_cast<std::ptrdiff_t>(j)));
    std::vector<c10::intrusive_ptr<c10d::Work>> works;
    try {
      std::vector<at::Tensor> one{flat};
      c10d::BroadcastOptions bo;
      bo.rootRank = 0;
      works.push_back(impl_->pg->broadcast(one, bo));
    } catch (const std::exception& e) {
      impl_->fail(what, e);
    }
    impl_->wait_all(works, what);
    int64_t off = 0;
    for (size_t k = i; k < j; ++k) {
      bytes[k].copy_(flat.slice(0, off, off + bytes[k].numel()));
      off += bytes[k].numel();
    }
    i = j;
  }
  for (size_t k = 0; k < tensors.size(); ++k)
    if (!tensors[k].is_contiguous()) tensors[k].detach().copy_(dense[k]);
}

void ProcessGroup::barrier(const std::string& what) {
  impl_->check_usable(what);
  std::vector<c10::intrusive_ptr<c10d::Work>> works;
  try {
    works.push_back(impl_->pg->barrier());
  } catch (const std::exception& e) {
    impl_->fail(what, e);
  }
  impl_->wait_all(works, what);
}

void ProcessGroup::rank0_done(const std::string& key) {
  const std::string what = "waiting for rank 0 to finish " + key;
  impl_->check_usable(what);
  const std::string k = "vtla/rank0_done/" + key;
  try {
    if (impl_->opt.rank == 0) {
      impl_->store->set(k, std::vector<uint8_t>{1});
      impl_->store->get(k);  // a round trip: the store has handled the set (and woken the waiters) before rank 0 goes on
    } else {
      impl_->store->wait({k}, ms(impl_->opt.rank0_io_timeout_s));
    }
  } catch (const std::exception& e) {
    impl_->broken = true;
    throw Error(kWhere, impl_->who() + ": " + what + " failed: " + message_of(e) + " (did rank 0 exit?)");
  }
}

}  // namespace vtla::train
