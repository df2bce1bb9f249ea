#include "pbvr_tf_json.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char* slurp(const char* path)
{
  FILE* f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n)
  {
    free(buf);
    buf = NULL;
  }
  if (buf)
    buf[n] = '\0';
  fclose(f);
  return buf;
}

/* The numbers of the array that follows "key": at p. */
static int read_numbers(const char* p, double** out)
{
  while (*p && *p != '[')
    ++p;
  if (*p != '[')
    return -1;
  ++p;
  int n = 0, cap = 64;
  double* v = malloc(sizeof(double) * (size_t)cap);
  for (;;)
  {
    while (*p && (isspace((unsigned char)*p) || *p == ','))
      ++p;
    if (*p == ']' || !*p)
      break;
    char* end;
    double d = strtod(p, &end);
    if (end == p)
    {
      free(v);
      return -1;
    }
    if (n == cap)
    {
      cap *= 2;
      v = realloc(v, sizeof(double) * (size_t)cap);
    }
    v[n++] = d;
    p = end;
  }
  if (*p != ']')
  {
    free(v);
    return -1;
  }
  *out = v;
  return n;
}

/* ParaView's (vtkPiecewiseFunction's) curve between two control points at
 * fraction f, with the left point's midpoint and sharpness. */
static double curve(double y1, double y2, double midpoint, double sharpness, double f)
{
  if (f < midpoint)
    f = 0.5 * f / midpoint;
  else
    f = 0.5 + 0.5 * (f - midpoint) / (1.0 - midpoint);
  if (sharpness > 0.99)
    return f < 0.5 ? y1 : y2;
  if (sharpness < 0.01)
    return (1.0 - f) * y1 + f * y2;
  if (f < 0.5)
    f = 0.5 * pow(f * 2.0, 1.0 + 10.0 * sharpness);
  else if (f > 0.5)
    f = 1.0 - 0.5 * pow((1.0 - f) * 2.0, 1.0 + 10.0 * sharpness);
  double s = f * f;
  double t = s * f;
  double h1 = 2.0 * t - 3.0 * s + 1.0, h2 = -2.0 * t + 3.0 * s, h3 = t - 2.0 * s + f, h4 = t - s;
  double slope = (y2 - y1) * (1.0 - sharpness);
  double v = h1 * y1 + h2 * y2 + h3 * slope + h4 * slope;
  return v < 0.0 ? 0.0 : v;
}

int pbvr_tf_json_read(const char* path, double** x, double** alpha, char* err, int errlen)
{
  char* text = slurp(path);
  if (!text)
  {
    snprintf(err, (size_t)errlen, "cannot read %s", path);
    return -1;
  }
  const char* key = strstr(text, "\"Points\""); /* not "RGBPoints": the quote differs */
  if (!key)
  {
    snprintf(err, (size_t)errlen, "%s has no \"Points\" (opacity) array", path);
    free(text);
    return -1;
  }
  double* v = NULL;
  int n = read_numbers(key + 8, &v);
  free(text);
  if (n < 4 || n % 4 != 0)
  {
    free(v);
    snprintf(err, (size_t)errlen, "%s: \"Points\" must hold x, alpha, midpoint, sharpness quadruples", path);
    return -1;
  }
  int points = n / 4;
  const int refine = 32;
  int cap = points + (points - 1) * refine;
  *x = malloc(sizeof(double) * (size_t)cap);
  *alpha = malloc(sizeof(double) * (size_t)cap);
  int m = 0;
  for (int i = 0; i < points; ++i)
  {
    double xi = v[4 * i], ai = v[4 * i + 1], mid = v[4 * i + 2], sharp = v[4 * i + 3];
    (*x)[m] = xi;
    (*alpha)[m++] = ai;
    if (i + 1 == points)
      break;
    if (fabs(mid - 0.5) < 1e-9 && sharp < 0.01)
      continue; /* linear: nothing to refine */
    double xj = v[4 * i + 4], aj = v[4 * i + 5];
    for (int r = 1; r < refine; ++r)
    {
      double f = (double)r / refine;
      (*x)[m] = xi + f * (xj - xi);
      (*alpha)[m++] = curve(ai, aj, mid, sharp, f);
    }
  }
  free(v);
  return m;
}
