#include "icedem/engine/communicator.hpp"

#include <algorithm>

namespace icedem {

double Communicator::max(double value) {
  Bytes mine;
  ByteWriter(mine).put(value);
  double worst = value;
  for (const Bytes& b : all_gather(mine)) worst = std::max(worst, ByteReader(b).get<double>());
  return worst;
}

class ThreadWorld::Rank final : public Communicator {
 public:
  Rank(ThreadWorld& world, int rank) : world_(world), rank_(rank) {}
  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return world_.size(); }

  std::vector<Bytes> exchange(const std::vector<Bytes>& to) override {
    const auto n = static_cast<std::size_t>(size()), me = static_cast<std::size_t>(rank_);
    if (to.size() != n) throw std::invalid_argument("exchange: one message per rank");
    world_.mail_[me] = to;
    world_.barrier_.arrive_and_wait();
    std::vector<Bytes> from(n);
    for (std::size_t r = 0; r < n; ++r) from[r] = world_.mail_[r][me];
    world_.barrier_.arrive_and_wait();  // every rank has read its mail before the next is posted
    return from;
  }

  std::vector<Bytes> all_gather(const Bytes& mine) override {
    return exchange(std::vector<Bytes>(static_cast<std::size_t>(size()), mine));
  }

 private:
  ThreadWorld& world_;
  int rank_;
};

ThreadWorld::~ThreadWorld() = default;

Communicator& ThreadWorld::rank(int r) { return *ranks_.at(static_cast<std::size_t>(r)); }

ThreadWorld::ThreadWorld(int ranks)
    : mail_(static_cast<std::size_t>(std::max(ranks, 1))),
      barrier_(static_cast<std::ptrdiff_t>(std::max(ranks, 1))) {
  if (ranks < 1) throw std::invalid_argument("ThreadWorld: at least one rank");
  for (int r = 0; r < ranks; ++r) ranks_.push_back(std::make_unique<Rank>(*this, r));
}

}  // namespace icedem
