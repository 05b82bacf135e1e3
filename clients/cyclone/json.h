#ifndef SWARMTWIN_CLIENTS_CYCLONE_JSON_H
#define SWARMTWIN_CLIENTS_CYCLONE_JSON_H
/// A minimal streaming JSON writer to a FILE: one value per call, commas and escaping handled here.
/// Doubles are printed with 17 significant digits, so that a reader gets the exact double back;
/// NaN and infinities, which JSON cannot hold, are printed as null. Not thread-safe.

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

enum { kJsonMaxDepth = 16 };

typedef struct Json {
  FILE* file;
  int depth;
  bool first[kJsonMaxDepth];  ///< per open container: no member written yet
} Json;

Json JsonOn(FILE* file);
/// key is the member name inside an object, NULL inside an array or at the top level.
void JsonBeginObject(Json* json, const char* key);
void JsonEndObject(Json* json);
void JsonBeginArray(Json* json, const char* key);
void JsonEndArray(Json* json);
void JsonUint(Json* json, const char* key, uint64_t value);
void JsonInt(Json* json, const char* key, int64_t value);
void JsonDouble(Json* json, const char* key, double value);
void JsonBool(Json* json, const char* key, bool value);
/// value is NUL-terminated; bytes below 0x20, '"' and '\\' are escaped.
void JsonString(Json* json, const char* key, const char* value);

#endif
