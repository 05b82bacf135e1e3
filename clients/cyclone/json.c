#include "clients/cyclone/json.h"

#include "clients/cyclone/check.h"

#include <inttypes.h>
#include <math.h>

Json JsonOn(FILE* file) {
  Json json = {.file = file, .depth = 0};
  json.first[0] = true;
  return json;
}

static void WriteEscaped(FILE* file, const char* s) {
  fputc('"', file);
  for (const unsigned char* p = (const unsigned char*)s; *p != '\0'; ++p) {
    switch (*p) {
      case '"': fputs("\\\"", file); break;
      case '\\': fputs("\\\\", file); break;
      case '\n': fputs("\\n", file); break;
      case '\t': fputs("\\t", file); break;
      case '\r': fputs("\\r", file); break;
      default:
        if (*p < 0x20) {
          fprintf(file, "\\u%04x", (unsigned)*p);
        } else {
          fputc(*p, file);
        }
    }
  }
  fputc('"', file);
}

// Writes the separator and the key of the next member of the innermost container.
static void Member(Json* json, const char* key) {
  if (!json->first[json->depth]) fputc(',', json->file);
  json->first[json->depth] = false;
  if (key != NULL) {
    WriteEscaped(json->file, key);
    fputc(':', json->file);
  }
}

static void Open(Json* json, const char* key, char bracket) {
  Member(json, key);
  if (json->depth + 1 >= kJsonMaxDepth) Fail(kExitInternal, "JSON nesting deeper than %d", kJsonMaxDepth);
  fputc(bracket, json->file);
  ++json->depth;
  json->first[json->depth] = true;
}

static void Close(Json* json, char bracket) {
  if (json->depth == 0) Fail(kExitInternal, "JSON container closed twice");
  --json->depth;
  fputc(bracket, json->file);
}

void JsonBeginObject(Json* json, const char* key) { Open(json, key, '{'); }
void JsonEndObject(Json* json) { Close(json, '}'); }
void JsonBeginArray(Json* json, const char* key) { Open(json, key, '['); }
void JsonEndArray(Json* json) { Close(json, ']'); }

void JsonUint(Json* json, const char* key, uint64_t value) {
  Member(json, key);
  fprintf(json->file, "%" PRIu64, value);
}

void JsonInt(Json* json, const char* key, int64_t value) {
  Member(json, key);
  fprintf(json->file, "%" PRId64, value);
}

void JsonDouble(Json* json, const char* key, double value) {
  Member(json, key);
  if (isfinite(value)) {
    fprintf(json->file, "%.17g", value);
  } else {
    fputs("null", json->file);
  }
}

void JsonBool(Json* json, const char* key, bool value) {
  Member(json, key);
  fputs(value ? "true" : "false", json->file);
}

void JsonString(Json* json, const char* key, const char* value) {
  Member(json, key);
  WriteEscaped(json->file, value);
}
