#include "clients/cyclone/check.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void Fail(int code, const char* format, ...) {
  va_list args;
  va_start(args, format);
  fputs("swarmtwin-cyclone: ", stderr);
  vfprintf(stderr, format, args);
  fputc('\n', stderr);
  va_end(args);
  fflush(stdout);
  exit(code);
}

dds_entity_t CheckEntity(dds_entity_t entity, const char* operation) {
  if (entity <= 0) {
    Fail(kExitMiddleware, "%s failed: %s (%d)", operation, dds_strretcode(entity), (int)entity);
  }
  return entity;
}

dds_return_t CheckDds(dds_return_t ret, const char* operation) {
  if (ret < 0) Fail(kExitMiddleware, "%s failed: %s (%d)", operation, dds_strretcode(ret), (int)ret);
  return ret;
}

void* CheckedCalloc(size_t count, size_t size) {
  void* p = calloc(count == 0 ? 1 : count, size == 0 ? 1 : size);
  if (p == NULL) Fail(kExitInternal, "out of memory allocating %zu x %zu bytes", count, size);
  return p;
}
