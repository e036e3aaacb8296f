#pragma once

// Random descriptors shaped like the junction decoder's learned models: non-negative,
// about a third of the values non-zero, unit length (for ModelBank's tests and bench).

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace wayword::test {

inline std::vector<float> sparseUnitDescriptor(std::mt19937 &random, std::size_t dims, float nonZero = 0.34f)
{
	std::uniform_real_distribution<float> value(0.0f, 1.0f);
	std::vector<float> d(dims, 0.0f);
	float norm = 0.0f;
	for (float &v : d) {
		if (value(random) < nonZero)
			v = value(random);
		norm += v * v;
	}
	if (norm > 0.0f)
		for (float &v : d)
			v /= std::sqrt(norm);
	return d;
}

} /* namespace wayword::test */
