// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Copies a plain record word by word with atomic accesses. A seqlock reader may copy while the
// writer changes the record; doing it through atomic_ref keeps that race defined, and the
// sequence check discards a torn copy.
//
// The stores are release and the loads acquire, word by word, instead of relaxed accesses
// between fences: a reader that sees any new word then also sees the writer's odd sequence
// number, which is all the seqlock needs, and ThreadSanitizer (which cannot model fences) can
// check it. On x86 both are plain moves.

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace nacelle::link {

template <class T>
concept WordCopyable = std::is_trivially_copyable_v<T> && sizeof(T) % 8 == 0 && alignof(T) >= 8;

template <WordCopyable T>
void atomicStore(T& destination, const T& source) {
  std::uint64_t words[sizeof(T) / 8];
  std::memcpy(words, &source, sizeof(T));
  auto* out = reinterpret_cast<std::uint64_t*>(&destination);
  for (std::size_t i = 0; i < sizeof(T) / 8; ++i)
    std::atomic_ref<std::uint64_t>(out[i]).store(words[i], std::memory_order_release);
}

template <WordCopyable T>
void atomicLoad(T& destination, const T& source) {
  std::uint64_t words[sizeof(T) / 8];
  auto* in = reinterpret_cast<std::uint64_t*>(const_cast<T*>(&source));
  for (std::size_t i = 0; i < sizeof(T) / 8; ++i)
    words[i] = std::atomic_ref<std::uint64_t>(in[i]).load(std::memory_order_acquire);
  std::memcpy(&destination, words, sizeof(T));
}

}  // namespace nacelle::link
