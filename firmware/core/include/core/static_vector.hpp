#pragma once
/// @file static_vector.hpp
/// Fixed-capacity containers (ETL style). `IVector<T>` is the size-erased base, so algorithms take `IVector<T>&`
/// and are compiled once per element type, not once per capacity. `StaticVector<T, N>` owns its storage inline.
/// A push onto a full vector does not store, returns false and increments `overflowCount()`: overflow is an error
/// the caller sees and counts, never silent truncation. Nothing here allocates; all of it is allowed in the frame loop.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace arreg {

template <typename T>
class IVector {
 public:
  IVector(const IVector&) = delete;
  IVector& operator=(const IVector&) = delete;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == capacity_; }
  /// Pushes that were refused because the vector was full, since construction or the last resetOverflow().
  uint32_t overflowCount() const { return overflowCount_; }
  void resetOverflow() { overflowCount_ = 0; }
  /// Counts an element refused by a bound tighter than the capacity (a caller's work budget).
  void countOverflow() { ++overflowCount_; }

  /// Appends `v`; false (and counted) if full.
  [[nodiscard]] bool push_back(const T& v) {
    if (size_ == capacity_) {
      ++overflowCount_;
      return false;
    }
    data_[size_++] = v;
    return true;
  }
  /// Appends a default T and returns it, or nullptr (counted) if full.
  [[nodiscard]] T* emplaceDefault() {
    if (size_ == capacity_) {
      ++overflowCount_;
      return nullptr;
    }
    data_[size_] = T{};
    return &data_[size_++];
  }
  void pop_back() {
    if (size_ > 0) --size_;
  }
  void clear() { size_ = 0; }
  /// Takes elements [size(), n) as written: for a fast producer that stores through data() up to capacity() and
  /// then commits once (the caller has checked n <= capacity(); larger n is clamped).
  void commitSize(std::size_t n) { size_ = n < capacity_ ? n : capacity_; }
  /// Shrinks to `n` elements (no-op when n >= size()).
  void truncate(std::size_t n) {
    if (n < size_) size_ = n;
  }

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& back() { return data_[size_ - 1]; }
  const T& back() const { return data_[size_ - 1]; }

 protected:
  IVector(T* storage, std::size_t capacity) : data_(storage), capacity_(capacity) {}
  ~IVector() = default;

 private:
  T* data_;
  std::size_t size_ = 0;
  std::size_t capacity_;
  uint32_t overflowCount_ = 0;
};

namespace detail {
/// Storage first, so it exists before IVector<T> takes its address (base-from-member idiom).
template <typename T, std::size_t N>
struct StaticVectorStorage {
  std::array<T, N> storage_{};
};
}  // namespace detail

template <typename T, std::size_t N>
class StaticVector : private detail::StaticVectorStorage<T, N>, public IVector<T> {
 public:
  static constexpr std::size_t kCapacity = N;
  StaticVector() : detail::StaticVectorStorage<T, N>(), IVector<T>(this->storage_.data(), N) {}
};

/// A fixed-capacity FIFO. A push onto a full ring refuses the new element and counts it (the oldest data is
/// kept: for byte streams the parser must see a gap it can detect, not silently spliced bytes).
template <typename T, std::size_t N>
class RingBuffer {
  static_assert(N > 0);

 public:
  static constexpr std::size_t kCapacity = N;
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }
  uint32_t overflowCount() const { return overflowCount_; }

  [[nodiscard]] bool push(const T& v) {
    if (size_ == N) {
      ++overflowCount_;
      return false;
    }
    storage_[(head_ + size_) % N] = v;
    ++size_;
    return true;
  }
  /// Removes the oldest element into `out`; false when empty.
  [[nodiscard]] bool pop(T& out) {
    if (size_ == 0) return false;
    out = storage_[head_];
    head_ = (head_ + 1) % N;
    --size_;
    return true;
  }
  /// The i-th oldest element, i < size().
  const T& peek(std::size_t i) const { return storage_[(head_ + i) % N]; }
  void clear() { head_ = size_ = 0; }

 private:
  std::array<T, N> storage_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  uint32_t overflowCount_ = 0;
};

}  // namespace arreg
