#include "temp_dir.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wayword::test {

namespace fs = std::filesystem;

TempDir::TempDir()
{
	std::string pattern = (fs::temp_directory_path() / "wayword-test-XXXXXX").string();
	if (!mkdtemp(pattern.data()))
		throw std::runtime_error("mkdtemp failed");
	path_ = pattern;
}

TempDir::~TempDir()
{
	std::error_code ec;
	fs::remove_all(path_, ec);
}

void copyTree(const std::string &from, const std::string &to)
{
	fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

std::string readText(const std::string &path)
{
	std::ifstream in(path, std::ios::binary);
	std::ostringstream content;
	content << in.rdbuf();
	return content.str();
}

void writeText(const std::string &path, const std::string &content)
{
	std::ofstream out(path, std::ios::binary | std::ios::trunc);
	out << content;
}

std::string tinyReplayDir()
{
	return std::string(WAYWORD_TEST_DATA_DIR) + "/tiny_replay";
}

} /* namespace wayword::test */
