/* The lookup table sampled at n values over its range: the one function
 * that the filter (the particles' uint8 Colors, through pbvr_map_colors)
 * and the mapper (its table texture and the CPU path's table) sample a
 * vtkScalarsToColors with. Header-only (PBVR::Rendering includes it).
 *
 * The two readers index the table differently, so each keeps its own
 * placement of the n values, and its own arithmetic, bit for bit:
 *
 *   Ends     value k = lo + (hi - lo) k / (n - 1): entry 0 at lo, entry
 *            n - 1 at hi; read at the nearest entry
 *            (pbvr_map_colors: round((s - lo) (n - 1) / (hi - lo))).
 *   Middles  t = (k + 1/2) / n, value k = lo + t (hi - lo), or with
 *            LogSpacing and a log table of positive range
 *            10^(log10 lo + t (log10 hi - log10 lo)): entry k at the middle
 *            of the k-th of n equal steps; read linearly between the
 *            middles and clamped to the end entries (a texture of n texels
 *            with linear filtering, and pbvr_splat's table).
 *
 * The values go through MapScalars (VTK_COLOR_MODE_MAP_SCALARS) with
 * VTK_RGB (3 components) or VTK_RGBA (4). */
#ifndef vtkPBVRColorTable_h
#define vtkPBVRColorTable_h

#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vtkPBVRColorTable
{
/* The entries the filter and the mapper sample. */
constexpr int Size = 4096;

enum Placement
{
  Ends,   /* k / (n - 1) of the range: both ends are entries */
  Middles /* (k + 1/2) / n of the range: the middles of n steps */
};

struct Table
{
  std::vector<unsigned char> Bytes; /* n entries of Components bytes */
  int Components = 3;
  double Range[2] = { 0.0, 1.0 };   /* the table's range */
  bool Log = false;                 /* the values were spaced in log10 */
};

/* The value of entry k of n over [range[0], range[1]]. */
inline double Value(const double range[2], int k, int n, Placement at, bool log)
{
  if (at == Ends)
    return log ? std::pow(10.0,
                   std::log10(range[0]) + (std::log10(range[1]) - std::log10(range[0])) * k / (n - 1.0))
               : range[0] + (range[1] - range[0]) * k / (n - 1.0);
  const double t = (k + 0.5) / n;
  return log ? std::pow(10.0, std::log10(range[0]) + t * (std::log10(range[1]) - std::log10(range[0])))
             : range[0] + t * (range[1] - range[0]);
}

/* lut sampled at n values placed `at`, in log10 when logSpacing and the
 * table is logarithmic over a positive range, as components (3: RGB,
 * 4: RGBA) bytes an entry. */
inline Table Sample(vtkScalarsToColors* lut, int n, Placement at, bool logSpacing, int components)
{
  Table table;
  const double* range = lut->GetRange();
  table.Range[0] = range[0];
  table.Range[1] = range[1];
  table.Log = logSpacing && lut->UsingLogScale() && range[0] > 0.0 && range[1] > 0.0;
  table.Components = components;
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(n);
  for (int k = 0; k < n; k++)
    values->SetValue(k, Value(table.Range, k, n, at, table.Log));
  vtkSmartPointer<vtkUnsignedCharArray> mapped = vtk::TakeSmartPointer(lut->MapScalars(
    values, VTK_COLOR_MODE_MAP_SCALARS, -1, components == 4 ? VTK_RGBA : VTK_RGB));
  const int nc = mapped->GetNumberOfComponents();
  table.Bytes.resize(static_cast<size_t>(components) * n);
  for (int k = 0; k < n; k++)
    for (int c = 0; c < components; c++)
      table.Bytes[static_cast<size_t>(components) * k + c] = mapped->GetValue(k * nc + std::min(c, nc - 1));
  return table;
}
}

#endif
