#include "io/json.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace sdeu {

Json &Json::operator[](const std::string &key) {
  kind_ = Kind::Object;
  for (auto &m : members_)
    if (m.first == key) return m.second;
  members_.emplace_back(key, Json());
  return members_.back().second;
}

namespace {
void write_string(std::string &out, const std::string &s) {
  out += '"';
  for (char c : s) {
    switch (c) {
    case '"': out += "\\\""; break;
    case '\\': out += "\\\\"; break;
    case '\n': out += "\\n"; break;
    case '\t': out += "\\t"; break;
    default:
      if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out += buf;
      } else {
        out += c;
      }
    }
  }
  out += '"';
}
} // namespace

void Json::write(std::string &out, int indent, int level) const {
  const std::string pad(indent * (level + 1), ' '), pad0(indent * level, ' ');
  const char *nl = indent > 0 ? "\n" : "";
  switch (kind_) {
  case Kind::Null: out += "null"; break;
  case Kind::Bool: out += bool_ ? "true" : "false"; break;
  case Kind::Number: {
    if (!std::isfinite(number_)) { out += "null"; break; }
    char buf[32];
    if (integer_) std::snprintf(buf, sizeof buf, "%.0f", number_);
    else std::snprintf(buf, sizeof buf, "%.17g", number_);
    out += buf;
    break;
  }
  case Kind::String: write_string(out, string_); break;
  case Kind::Array: {
    bool flat = true; // short numeric arrays on one line
    for (const auto &v : items_) flat = flat && v.kind_ != Kind::Array && v.kind_ != Kind::Object;
    flat = flat && items_.size() <= 8;
    out += '[';
    for (std::size_t i = 0; i < items_.size(); ++i) {
      if (i) out += flat ? ", " : ",";
      if (!flat) out += nl + pad;
      items_[i].write(out, indent, level + 1);
    }
    if (!flat && !items_.empty()) out += nl + pad0;
    out += ']';
    break;
  }
  case Kind::Object: {
    out += '{';
    for (std::size_t i = 0; i < members_.size(); ++i) {
      if (i) out += ',';
      out += nl + pad;
      write_string(out, members_[i].first);
      out += ": ";
      members_[i].second.write(out, indent, level + 1);
    }
    if (!members_.empty()) out += nl + pad0;
    out += '}';
    break;
  }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  write(out, indent, 0);
  out += '\n';
  return out;
}

void write_file_atomically(const std::string &path, const std::string &text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE *f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                  ::fsync(::fileno(f)) == 0;
  std::fclose(f);
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + why);
  }
}

void make_output_directory(const std::string &dir) {
  if (dir.empty()) throw std::runtime_error("empty output directory name");
  std::string partial;
  for (std::size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!partial.empty() && ::mkdir(partial.c_str(), 0777) != 0 && errno != EEXIST)
        throw std::runtime_error("cannot create output directory '" + partial + "': " + std::strerror(errno));
    }
    if (i < dir.size()) partial += dir[i];
  }
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::runtime_error("output directory '" + dir + "' is not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error("output directory '" + dir + "' is not writable");
}

} // namespace sdeu
