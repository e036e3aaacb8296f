#pragma once

// One-dimensional resampling as the junction decoder normalises its crops: the mean
// over the source interval an output sample covers when shrinking (OpenCV's
// INTER_AREA), linear interpolation when growing. cv::resize allocates its tables on
// every call; these are built into buffers sized once.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wayword::textspot {

/*
 * ResampleTaps: the source samples and weights of each output sample, from n inputs
 * to m outputs. apply() gives sampleAt()'s value for every output (the same
 * double-precision terms, summed in the same order: bit for bit unless the compiler
 * fuses multiply-adds differently in the two, as GCC does on arm64), but the index and weight
 * arithmetic is done once per (n, m), not once per row: a crop's 30 rows share
 * their horizontal taps, and its columns their vertical ones. The decoder applies
 * the single-precision unitWeight()s (applyUnit()); apply() is their exact
 * double-precision reference, which the tests hold to sampleAt().
 *
 * Thread contract: not thread-safe; one per user. Ownership: owns its buffers, sized
 * by the constructor for at most max_inputs and max_outputs; build() allocates nothing.
 */
class ResampleTaps
{
public:
	ResampleTaps(int max_inputs, int max_outputs);

	/* Taps from n inputs to m outputs; false (and nothing built) beyond the capacities or for n, m < 1. */
	bool build(int n, int m);
	int inputs() const { return n_; }
	int outputs() const { return m_; }

	/* Output i from inputs read by get(k), k in [0, n). */
	template<typename Get>
	double apply(Get get, int i) const
	{
		double sum = 0.0;
		for (int t = first_[static_cast<std::size_t>(i)]; t < first_[static_cast<std::size_t>(i) + 1]; ++t)
			sum += get(source_[static_cast<std::size_t>(t)]) * weight_[static_cast<std::size_t>(t)];
		return sum / divisor_[static_cast<std::size_t>(i)];
	}
	/* The taps of output i, for loops that run over many rows at once. */
	int firstTap(int i) const { return first_[static_cast<std::size_t>(i)]; }
	int endTap(int i) const { return first_[static_cast<std::size_t>(i) + 1]; }
	int source(int tap) const { return source_[static_cast<std::size_t>(tap)]; }
	double weight(int tap) const { return weight_[static_cast<std::size_t>(tap)]; }
	double divisor(int i) const { return divisor_[static_cast<std::size_t>(i)]; }
	/*
	 * weight(tap) / divisor(its output) in single precision: the taps of an output sum
	 * to 1 within a few float units, so a loop applies them with one multiply-add a
	 * tap and no division. The decoder rounds its crops to 8 bits, where that is
	 * exact but for a rare half-level tie.
	 */
	float unitWeight(int tap) const { return unit_[static_cast<std::size_t>(tap)]; }
	/* apply() with unitWeight(): float sums, for 8-bit images. */
	template<typename Get>
	float applyUnit(Get get, int i) const
	{
		float sum = 0.0f;
		for (int t = first_[static_cast<std::size_t>(i)]; t < first_[static_cast<std::size_t>(i) + 1]; ++t)
			sum += get(source_[static_cast<std::size_t>(t)]) * unit_[static_cast<std::size_t>(t)];
		return sum;
	}

	/*
	 * Output row i of a vertical pass over 8-bit rows: out[x] for x in [0, width) is the
	 * sum of rowAt(source)[x] x unitWeight over the taps of i (applyUnit's terms, a row
	 * at a time, so the inner loop runs along memory and vectorises).
	 */
	template<typename RowAt>
	void accumulateRow(int i, RowAt rowAt, int width, float *out) const
	{
		std::fill_n(out, width, 0.0f);
		for (int t = firstTap(i); t < endTap(i); ++t) {
			const std::uint8_t *in = rowAt(source(t));
			const float w = unitWeight(t);
			for (int x = 0; x < width; ++x)
				out[x] += static_cast<float>(in[x]) * w;
		}
	}

	/* The plain formula for one output, without tables (the reference of the tests). */
	template<typename Get>
	static double sampleAt(Get get, int n, int m, int i);

private:
	int maxInputs_, maxOutputs_, n_ = 0, m_ = 0;
	std::vector<int> first_;     /* m + 1 offsets into source_ / weight_ */
	std::vector<int> source_;    /* at most n + 2 m taps */
	std::vector<double> weight_;
	std::vector<double> divisor_; /* per output: the covered length (shrinking) or 1 */
	std::vector<float> unit_;     /* weight_ / divisor_ of each tap's output */
};

template<typename Get>
double ResampleTaps::sampleAt(Get get, int n, int m, int i)
{
	const double scale = static_cast<double>(n) / m;
	if (scale >= 1.0) {
		const double a = i * scale, b = std::min<double>((i + 1) * scale, n);
		double sum = 0.0;
		for (int k = static_cast<int>(a); k < b; ++k)
			sum += get(k) * (std::min<double>(k + 1, b) - std::max<double>(k, a));
		return sum / (b - a);
	}
	const double x = std::clamp((i + 0.5) * scale - 0.5, 0.0, static_cast<double>(n - 1));
	const int k = static_cast<int>(x);
	const double f = x - k;
	return get(k) * (1.0 - f) + get(std::min(k + 1, n - 1)) * f;
}

} /* namespace wayword::textspot */
