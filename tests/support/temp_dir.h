#pragma once

#include <string>

namespace wayword::test {

/* A fresh directory under the system temp dir, removed with its content at scope end. */
class TempDir
{
public:
	TempDir();
	~TempDir();
	TempDir(const TempDir &) = delete;
	TempDir &operator=(const TempDir &) = delete;

	const std::string &path() const { return path_; }
	std::string operator/(const std::string &name) const { return path_ + "/" + name; }

private:
	std::string path_;
};

/* Copies a directory tree (used to make broken variants of a good replay). */
void copyTree(const std::string &from, const std::string &to);

/* The whole content of a file, or "" if it cannot be read. */
std::string readText(const std::string &path);
void writeText(const std::string &path, const std::string &content);

/* Path of the tiny replay shipped in tests/data. */
std::string tinyReplayDir();

} /* namespace wayword::test */
