#pragma once

// Errors as values. Every fallible public call in Wayword returns a Status or an
// Expected<T>; exceptions never cross the API. A message always says what failed and
// where (file:line, configuration key or device) so a user can fix the input.

#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>

namespace wayword {

enum class StatusCode : std::uint8_t {
	kOk = 0,
	kInvalidArgument,   // the caller passed something unusable
	kParseError,        // a file's content is malformed
	kNotFound,          // a file, key or device does not exist
	kIoError,           // reading or writing failed
	kOutOfRange,        // a value or index lies outside what is allowed
	kResourceExhausted, // a fixed capacity is full
	kUnavailable,       // a device or core is not present on this machine
	kFailedPrecondition,
	kEndOfStream,       // a source has no more samples: not a failure
	kInternal,          // a bug in Wayword
};

std::string_view statusCodeName(StatusCode code);

/*
 * Status: success, or a code with a human-readable message.
 *
 * Thread contract: a value type; distinct objects may be used from any thread.
 * Copying an error copies its message, so errors belong on cold paths only.
 */
class [[nodiscard]] Status
{
public:
	Status() = default;
	Status(StatusCode code, std::string message)
		: code_(code), message_(std::move(message))
	{
	}

	static Status ok() { return Status(); }

	bool isOk() const { return code_ == StatusCode::kOk; }
	explicit operator bool() const { return isOk(); }
	StatusCode code() const { return code_; }
	const std::string &message() const { return message_; }

	/* "parse error: rgb.txt:12: ..." */
	std::string toString() const;

	/* Prefixes the message with context, e.g. the file that was being read. */
	Status &prepend(std::string_view context);

private:
	StatusCode code_ = StatusCode::kOk;
	std::string message_;
};

namespace detail {
template<typename... Parts>
std::string concat(const Parts &...parts)
{
	std::ostringstream out;
	(out << ... << parts);
	return out.str();
}
} /* namespace detail */

/* Builds an error Status from message parts streamed together. */
template<typename... Parts>
Status makeError(StatusCode code, const Parts &...parts)
{
	return Status(code, detail::concat(parts...));
}

/*
 * Expected<T>: a T, or the Status saying why there is none.
 *
 * Thread contract: a value type, like T. Accessing value() of an error is a bug
 * and aborts (it is an invariant, not an input error).
 */
template<typename T>
class [[nodiscard]] Expected
{
public:
	Expected(T value) : value_(std::move(value)) {}
	Expected(Status status) : status_(std::move(status))
	{
		if (status_.isOk())
			status_ = Status(StatusCode::kInternal,
					 "Expected constructed from an OK status without a value");
	}

	bool hasValue() const { return value_.has_value(); }
	explicit operator bool() const { return hasValue(); }
	const Status &status() const { return status_; }

	T &value() &
	{
		checkValue();
		return *value_;
	}
	const T &value() const &
	{
		checkValue();
		return *value_;
	}
	T &&value() &&
	{
		checkValue();
		return std::move(*value_);
	}
	T *operator->() { return &value(); }
	const T *operator->() const { return &value(); }
	T &operator*() & { return value(); }
	const T &operator*() const & { return value(); }
	T &&operator*() && { return std::move(*this).value(); }

private:
	void checkValue() const;

	std::optional<T> value_;
	Status status_;
};

[[noreturn]] void abortOnBadExpectedAccess(const Status &status);

template<typename T>
void Expected<T>::checkValue() const
{
	if (!value_)
		abortOnBadExpectedAccess(status_);
}

} /* namespace wayword */

/*
 * Returns from the enclosing function when a Status-valued expression fails. The
 * local's name is made unique per use so that nested uses (a lambda passed to a
 * checked call) do not shadow each other.
 */
#define WAYWORD_CONCAT_INNER(a, b) a##b
#define WAYWORD_CONCAT(a, b) WAYWORD_CONCAT_INNER(a, b)
#define WAYWORD_RETURN_IF_ERROR(expr) WAYWORD_RETURN_IF_ERROR_IMPL(WAYWORD_CONCAT(wayword_status_, __COUNTER__), expr)
#define WAYWORD_RETURN_IF_ERROR_IMPL(name, expr)   \
	do {                                       \
		::wayword::Status name = (expr);   \
		if (!name.isOk())                  \
			return name;               \
	} while (0)
