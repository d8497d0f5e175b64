#pragma once
// An open-addressing hash map (linear probing, power-of-two table, at most half full)
// for the planners' hot lookups: one probe usually lands in the cache line that
// holds the value, where std::unordered_map chases a pointer per bucket. Insertion
// and lookup only; values live in the table, so pointers to them move on growth.
// clear() keeps the table, so a map reused across searches costs no fresh pages.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace sensable {

// Spreads a hash over all 64 bits (the splitmix64 finaliser): linear probing needs
// neighbouring keys to land far apart.
constexpr std::uint64_t mixBits(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

template <class Key, class Value, class Hash>
class FlatHashMap {
 public:
  explicit FlatHashMap(std::size_t capacity = 1024) { reset(capacity); }

  // The value stored under `key`, inserting `value` if there was none; the flag says
  // whether it was inserted.
  std::pair<Value*, bool> tryEmplace(const Key& key, const Value& value) {
    if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());
    Slot& s = probe(key);
    if (used(s)) return {&s.value, false};
    s = {key, value, generation_};
    ++size_;
    return {&s.value, true};
  }

  const Value* find(const Key& key) const {
    const Slot& s = const_cast<FlatHashMap*>(this)->probe(key);
    return used(s) ? &s.value : nullptr;
  }

  std::size_t size() const { return size_; }

  // Empties the map in constant time: slots of older generations count as empty.
  void clear() {
    size_ = 0;
    if (++generation_ == 0) reset(slots_.size());  // wrapped: really empty the slots once
  }

 private:
  struct Slot {
    Key key{};
    Value value{};
    std::uint32_t generation = 0;  // in use when it equals the map's
  };

  bool used(const Slot& s) const { return s.generation == generation_; }

  // The slot holding `key`, or the empty slot where it belongs.
  Slot& probe(const Key& key) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = mixBits(std::uint64_t(Hash{}(key))) & mask;; i = (i + 1) & mask) {
      Slot& s = slots_[i];
      if (!used(s) || s.key == key) return s;
    }
  }

  void reset(std::size_t capacity) {
    std::size_t n = 16;
    while (n < capacity) n *= 2;
    slots_.assign(n, Slot{});
    size_ = 0;
    generation_ = 1;
  }

  void rehash(std::size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    const std::uint32_t live = generation_;
    reset(capacity);
    for (Slot& s : old)
      if (s.generation == live) s.generation = generation_, probe(s.key) = s, ++size_;
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::uint32_t generation_ = 1;
};

}  // namespace sensable
