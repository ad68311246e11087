// Error handling around the CGNS mid-level library (C, return codes): every
// call goes through cgns_call, which throws std::runtime_error naming the file,
// what was being done and the library's own message; CgnsFile closes the file
// on every path out of a reader or writer.
#pragma once

#include <cgnslib.h>

#include <stdexcept>
#include <string>

namespace sdeu {

inline void cgns_call(int ier, const std::string &path, const std::string &what) {
  if (ier != CG_OK) throw std::runtime_error("CGNS file '" + path + "': " + what + ": " + cg_get_error());
}

class CgnsFile {
public:
  CgnsFile(const std::string &path, int mode) : path_(path) {
    cgns_call(cg_open(path.c_str(), mode, &fn_), path, mode == CG_MODE_READ ? "cannot read it as CGNS" : "cannot create it");
  }
  ~CgnsFile() {
    if (fn_ >= 0) cg_close(fn_); // on the way out of an error: the first error is the one reported
  }
  CgnsFile(const CgnsFile &) = delete;
  CgnsFile &operator=(const CgnsFile &) = delete;
  // closing writes the file out: a failure there is an error of the writer
  void close() {
    if (fn_ < 0) return;
    const int ier = cg_close(fn_);
    fn_ = -1;
    cgns_call(ier, path_, "closing it failed");
  }
  int fn() const { return fn_; }
  const std::string &path() const { return path_; }
  void call(int ier, const std::string &what) const { cgns_call(ier, path_, what); }

private:
  std::string path_;
  int fn_ = -1;
};

} // namespace sdeu
