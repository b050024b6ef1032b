#include "core/memory_budget.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/errors.hpp"

namespace cd {

namespace {

// Parses "123", "2G", "512M", "64k"; 0 when malformed.
double parse_bytes(const char* s) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || !(v > 0)) return 0.0;
  switch (*end) {
    case '\0': return v;
    case 'k': case 'K': return end[1] == '\0' ? v * 1e3 : 0.0;
    case 'm': case 'M': return end[1] == '\0' ? v * 1e6 : 0.0;
    case 'g': case 'G': return end[1] == '\0' ? v * 1e9 : 0.0;
    default: return 0.0;
  }
}

}  // namespace

double memory_budget() {
  const double pages = static_cast<double>(sysconf(_SC_PHYS_PAGES));
  const double page = static_cast<double>(sysconf(_SC_PAGE_SIZE));
  double budget = pages > 0 && page > 0 ? 0.6 * pages * page : 4e9;
  for (const int res : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit lim {};
    if (getrlimit(res, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY)
      budget = std::min(budget, 0.8 * static_cast<double>(lim.rlim_cur));
  }
  if (const char* env = std::getenv("CAGEDEFORM_MEMORY_LIMIT"); env && *env) {
    const double v = parse_bytes(env);
    if (v > 0) budget = std::min(budget, v);
  }
  return budget;
}

std::string bytes_text(double bytes) {
  char buf[32];
  if (bytes >= 1e9) std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
  else if (bytes >= 1e6) std::snprintf(buf, sizeof buf, "%.0f MB", bytes / 1e6);
  else std::snprintf(buf, sizeof buf, "%.0f kB", bytes / 1e3 < 1 ? 1.0 : bytes / 1e3);
  return buf;
}

void require_memory(double bytes, const std::string& what, const std::string& advice) {
  const double budget = memory_budget();
  if (bytes > budget)
    throw SolverError(what + " needs about " + bytes_text(bytes) + " but only " +
                      bytes_text(budget) + " may be used; " + advice + ".");
}

void require_dense_weights(int rows, int cols, const std::string& method, const std::string& advice) {
  require_memory(dense_weights_bytes(rows, cols),
                 method + " for " + std::to_string(rows) + " vertices and " +
                     std::to_string(cols) + " control points",
                 advice);
}

}  // namespace cd
