#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace wayword {

/*
 * FixedVector<T>: a vector whose capacity is fixed when it is built.
 *
 * Storage is reserved once in the constructor (start-up); push_back() past the
 * capacity fails and returns false instead of reallocating, so a hot path that
 * uses it never touches the heap. The caller decides whether a full vector is a
 * counted drop or an error.
 *
 * Thread contract: thread-bound, like std::vector.
 * Ownership: owns its elements.
 */
template<typename T>
class FixedVector
{
public:
	using value_type = T;
	using iterator = T *;
	using const_iterator = const T *;

	FixedVector() = default;
	explicit FixedVector(std::size_t capacity)
		: storage_(capacity ? static_cast<T *>(::operator new(capacity * sizeof(T),
								      std::align_val_t(alignof(T))))
				    : nullptr),
		  capacity_(capacity)
	{
	}
	FixedVector(const FixedVector &) = delete;
	FixedVector &operator=(const FixedVector &) = delete;
	FixedVector(FixedVector &&other) noexcept { swap(other); }
	FixedVector &operator=(FixedVector &&other) noexcept
	{
		if (this != &other) {
			FixedVector dying(std::move(*this));
			swap(other);
		}
		return *this;
	}
	~FixedVector()
	{
		clear();
		if (storage_)
			::operator delete(storage_, std::align_val_t(alignof(T)));
	}

	/* False (and nothing stored) when full. */
	[[nodiscard]] bool push_back(const T &value) { return emplace_back(value); }
	[[nodiscard]] bool push_back(T &&value) { return emplace_back(std::move(value)); }

	template<typename... Args>
	[[nodiscard]] bool emplace_back(Args &&...args)
	{
		if (size_ == capacity_)
			return false;
		new (storage_ + size_) T(std::forward<Args>(args)...);
		++size_;
		return true;
	}

	void pop_back()
	{
		--size_;
		storage_[size_].~T();
	}

	void clear()
	{
		if constexpr (!std::is_trivially_destructible_v<T>) {
			for (std::size_t i = 0; i < size_; ++i)
				storage_[i].~T();
		}
		size_ = 0;
	}

	std::size_t size() const { return size_; }
	std::size_t capacity() const { return capacity_; }
	bool empty() const { return size_ == 0; }
	bool full() const { return size_ == capacity_; }

	T &operator[](std::size_t i) { return storage_[i]; }
	const T &operator[](std::size_t i) const { return storage_[i]; }
	T &back() { return storage_[size_ - 1]; }
	const T &back() const { return storage_[size_ - 1]; }
	T *data() { return storage_; }
	const T *data() const { return storage_; }

	iterator begin() { return storage_; }
	iterator end() { return storage_ + size_; }
	const_iterator begin() const { return storage_; }
	const_iterator end() const { return storage_ + size_; }

private:
	void swap(FixedVector &other) noexcept
	{
		std::swap(storage_, other.storage_);
		std::swap(capacity_, other.capacity_);
		std::swap(size_, other.size_);
	}

	T *storage_ = nullptr;
	std::size_t capacity_ = 0;
	std::size_t size_ = 0;
};

} /* namespace wayword */
