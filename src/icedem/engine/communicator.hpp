// The messages a simulation decomposed over ranks needs (engine/decomposition.hpp), behind an
// interface: the command line implements it over MPI (apps/icedem/mpi_world.cpp), and
// ThreadWorld implements it with threads of one process as the ranks, for the tests. The library
// itself does not link MPI.
#pragma once

#include <barrier>
#include <cstddef>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace icedem {

using Bytes = std::vector<std::byte>;

class Communicator {
 public:
  virtual ~Communicator() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;
  // Sends to[r] to rank r (to.size() == size(), to[rank()] included); returns what each rank
  // sent to this one, by rank. Collective.
  virtual std::vector<Bytes> exchange(const std::vector<Bytes>& to) = 0;
  // Every rank's bytes, by rank, on every rank. Collective.
  virtual std::vector<Bytes> all_gather(const Bytes& mine) = 0;
  // The largest of every rank's value, on every rank (exact in any order). Collective.
  virtual double max(double value);
};

// One process's threads as the ranks: ThreadWorld world(4); then, on thread r,
// world.rank(r) is rank r's Communicator.
class ThreadWorld {
 public:
  explicit ThreadWorld(int ranks);
  ~ThreadWorld();
  ThreadWorld(const ThreadWorld&) = delete;
  ThreadWorld& operator=(const ThreadWorld&) = delete;
  [[nodiscard]] int size() const { return static_cast<int>(ranks_.size()); }
  Communicator& rank(int r);

 private:
  class Rank;
  std::vector<std::vector<Bytes>> mail_;  // mail_[from][to]
  std::barrier<> barrier_;
  std::vector<std::unique_ptr<Rank>> ranks_;
};

// Appends trivially copyable values to a message, and reads them back in the same order.
class ByteWriter {
 public:
  explicit ByteWriter(Bytes& out) : out_(out) {}
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &value, sizeof(T));
  }

 private:
  Bytes& out_;
};

class ByteReader {
 public:
  explicit ByteReader(const Bytes& in) : in_(in) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > in_.size()) throw std::runtime_error("message shorter than its contents");
    T value;
    std::memcpy(&value, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  [[nodiscard]] bool done() const { return at_ == in_.size(); }

 private:
  const Bytes& in_;
  std::size_t at_ = 0;
};

}  // namespace icedem
