/* The table of sampling methods (pbvr_method.h): keys, labels, and whether
 * ParaView offers each, by number. */
#include "pbvr_method.h"

#include <string.h>

typedef struct method_entry
{
  const char* key;
  const char* label;
  int offered;
} method_entry;

/* Indexed by number: a number twice is a warning (-Woverride-init), a gap
 * makes the array longer than the table. */
static const method_entry methods[] = {
#define PBVR_METHOD_ENTRY(symbol, number, key, label, offered) [number] = { key, label, offered },
  PBVR_METHOD_TABLE(PBVR_METHOD_ENTRY)
#undef PBVR_METHOD_ENTRY
};
_Static_assert(sizeof(methods) / sizeof(methods[0]) == PBVR_METHOD_COUNT,
  "the methods are numbered 0 .. PBVR_METHOD_COUNT - 1");

static const method_entry* entry(pbvr_method m)
{
  return ((int)m >= 0 && (int)m < PBVR_METHOD_COUNT) ? &methods[m] : NULL;
}

const char* pbvr_method_name(pbvr_method m)
{
  return entry(m) ? entry(m)->key : "unknown";
}

const char* pbvr_method_label(pbvr_method m)
{
  return entry(m) ? entry(m)->label : "unknown";
}

int pbvr_method_offered(pbvr_method m)
{
  return entry(m) ? entry(m)->offered : 0;
}

int pbvr_method_from_name(const char* name)
{
  for (int m = 0; name && m < PBVR_METHOD_COUNT; ++m)
    if (strcmp(name, methods[m].key) == 0)
      return m;
  return -1;
}

int pbvr_method_from_label(const char* label)
{
  for (int m = 0; label && m < PBVR_METHOD_COUNT; ++m)
    if (strcmp(label, methods[m].label) == 0)
      return m;
  return -1;
}
