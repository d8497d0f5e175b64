// The open-addressing hash map against std::map, with growth and worst-case collisions.
#include <catch2/catch.hpp>

#include <cstdint>
#include <map>
#include <random>

#include "engine/core/flat_hash_map.h"

namespace {

// Every key to one bucket: probing alone must keep keys apart.
struct CollidingHash {
  std::uint64_t operator()(std::uint64_t) const { return 7; }
};
struct IdentityHash {
  std::uint64_t operator()(std::uint64_t k) const { return k; }
};

}  // namespace

TEST_CASE("flat hash map agrees with std::map through growth", "[core]") {
  sensable::FlatHashMap<std::uint64_t, int, IdentityHash> flat(16);
  std::map<std::uint64_t, int> reference;
  std::mt19937_64 random(5);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t key = random() % 5000;  // repeats: about three tries per key
    const auto [value, inserted] = flat.tryEmplace(key, i);
    const auto [it, fresh] = reference.try_emplace(key, i);
    REQUIRE(inserted == fresh);
    REQUIRE(*value == it->second);
  }
  REQUIRE(flat.size() == reference.size());
  for (std::uint64_t key = 0; key < 6000; ++key) {
    const int* found = flat.find(key);
    const auto it = reference.find(key);
    REQUIRE((found != nullptr) == (it != reference.end()));
    if (found) REQUIRE(*found == it->second);
  }
}

TEST_CASE("flat hash map keeps colliding keys apart", "[core]") {
  sensable::FlatHashMap<std::uint64_t, int, CollidingHash> flat(4);
  for (int i = 0; i < 100; ++i) REQUIRE(flat.tryEmplace(std::uint64_t(i) * 1000, i).second);
  for (int i = 0; i < 100; ++i) REQUIRE(*flat.find(std::uint64_t(i) * 1000) == i);
  REQUIRE(flat.find(1) == nullptr);
  // A value stored under a key is changed through the returned pointer.
  *flat.tryEmplace(5000, -1).first = 42;
  REQUIRE(*flat.find(5000) == 42);
}

TEST_CASE("flat hash map clear empties it and keeps working", "[core]") {
  sensable::FlatHashMap<std::uint64_t, int, IdentityHash> flat(16);
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 500; ++i) REQUIRE(flat.tryEmplace(std::uint64_t(i + round), i).second);
    REQUIRE(flat.size() == 500);
    REQUIRE(*flat.find(std::uint64_t(round)) == 0);
    flat.clear();
    REQUIRE(flat.size() == 0);
    for (int i = 0; i < 600; ++i) REQUIRE(flat.find(std::uint64_t(i)) == nullptr);
  }
}
