// Strict parsing of command-line values shared by the subcommands; every error is a
// CommandError naming the flag and the text it got.
#pragma once
#include <string>
#include <vector>

namespace gt::app {

long parseInt(const std::string& flag, const std::string& text, long lo, long hi);
double parseReal(const std::string& flag, const std::string& text);
// "WxH", each side in [1, 16384].
void parseResolution(const std::string& flag, const std::string& text, int& w, int& h);
// The fields of "a,b,c" (empty fields kept).
std::vector<std::string> splitCommas(const std::string& text);
// Comma-separated lists: "1,4,16".
std::vector<int> parseIntList(const std::string& flag, const std::string& text, long lo, long hi);
std::vector<double> parseRealList(const std::string& flag, const std::string& text);

}  // namespace gt::app
