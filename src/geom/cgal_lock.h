// One lock for every entry point into CGAL code. CGAL is built without
// thread support (CMakeLists.txt: CGAL_HAS_NO_THREADS, which spares the lazy
// kernel a system call per exact evaluation), so its shared constants and
// reference counts are not atomic; holding this lock, calls from several
// threads run one at a time. No CGAL here: any stage may include it.
#ifndef RANGEBREP_GEOM_CGAL_LOCK_H_
#define RANGEBREP_GEOM_CGAL_LOCK_H_

#include <mutex>

namespace rangebrep::geom {

// Recursive: an entry point may call another.
inline std::recursive_mutex& CgalLock() {
  static std::recursive_mutex lock;
  return lock;
}

}  // namespace rangebrep::geom

#endif  // RANGEBREP_GEOM_CGAL_LOCK_H_
