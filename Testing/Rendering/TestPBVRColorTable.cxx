// vtkPBVRColorTable, the lookup-table sampler the filter and the mapper
// share, against the lookup table itself: every entry of both placements
// is the table's colour at the placement's value, byte for byte (Ends:
// lo + (hi - lo) k / (n - 1), both ends entries; Middles: the middle of the
// k-th of n steps, spaced in log10 for a log table). Prints "N passed, N failed".
#include "vtkPBVRColorTable.h"

#include <vtkColorTransferFunction.h>
#include <vtkDiscretizableColorTransferFunction.h>
#include <vtkNew.h>

#include <cmath>
#include <cstdio>

namespace
{
int passed = 0, failed = 0;

void Check(bool ok, const char* what)
{
  ok ? ++passed : ++failed;
  if (!ok)
    std::printf("FAILED: %s\n", what);
}

/* The table's bytes for one value, as MapScalars makes them. */
void Bytes(vtkScalarsToColors* lut, double v, int components, unsigned char* out)
{
  vtkNew<vtkDoubleArray> one;
  one->InsertNextValue(v);
  vtkSmartPointer<vtkUnsignedCharArray> m = vtk::TakeSmartPointer(
    lut->MapScalars(one, VTK_COLOR_MODE_MAP_SCALARS, -1, components == 4 ? VTK_RGBA : VTK_RGB));
  for (int c = 0; c < components; ++c)
    out[c] = m->GetValue(c);
}

/* Whether every entry of `t` is the table's colour at `value(k)`. */
template <class F>
bool EveryEntry(vtkScalarsToColors* lut, const vtkPBVRColorTable::Table& t, int n, F value)
{
  for (int k = 0; k < n; ++k)
  {
    unsigned char want[4];
    Bytes(lut, value(k), t.Components, want);
    for (int c = 0; c < t.Components; ++c)
      if (t.Bytes[static_cast<size_t>(t.Components) * k + c] != want[c])
        return false;
  }
  return true;
}
}

int main()
{
  vtkNew<vtkColorTransferFunction> lut;
  lut->AddRGBPoint(-2.0, 0.0, 0.1, 0.9);
  lut->AddRGBPoint(0.5, 0.9, 0.9, 0.2);
  lut->AddRGBPoint(3.0, 0.8, 0.0, 0.1);
  const int n = vtkPBVRColorTable::Size;
  Check(n == 4096, "4096 entries");

  const auto ends = vtkPBVRColorTable::Sample(lut, n, vtkPBVRColorTable::Ends, false, 3);
  Check(ends.Bytes.size() == 3u * n && ends.Components == 3, "Ends: n RGB entries");
  Check(ends.Range[0] == -2.0 && ends.Range[1] == 3.0 && !ends.Log, "Ends: the table's range, linear");
  Check(EveryEntry(lut, ends, n, [](int k) { return -2.0 + (3.0 - -2.0) * k / (n - 1.0); }),
    "Ends: entry k is the colour at lo + (hi - lo) k / (n - 1)");
  unsigned char lo[3], hi[3];
  Bytes(lut, -2.0, 3, lo);
  Bytes(lut, 3.0, 3, hi);
  Check(std::equal(lo, lo + 3, ends.Bytes.begin()) && std::equal(hi, hi + 3, ends.Bytes.end() - 3),
    "Ends: the first and last entries are the range's ends");

  const auto middles = vtkPBVRColorTable::Sample(lut, n, vtkPBVRColorTable::Middles, true, 4);
  Check(middles.Bytes.size() == 4u * n && middles.Components == 4 && !middles.Log,
    "Middles: n RGBA entries, a linear table spaced linearly");
  Check(EveryEntry(lut, middles, n, [](int k) { return -2.0 + (k + 0.5) / n * (3.0 - -2.0); }),
    "Middles: entry k is the colour at the middle of the k-th step");

  vtkNew<vtkDiscretizableColorTransferFunction> logLut; /* ParaView's colour maps */
  logLut->AddRGBPoint(1.0, 0.0, 0.0, 1.0);
  logLut->AddRGBPoint(1000.0, 1.0, 1.0, 0.0);
  logLut->SetUseLogScale(1);
  const auto logs = vtkPBVRColorTable::Sample(logLut, 64, vtkPBVRColorTable::Middles, true, 4);
  Check(logs.Log, "a log table of positive range is spaced in log10");
  Check(EveryEntry(logLut, logs, 64, [](int k) { return std::pow(10.0, 0.0 + (k + 0.5) / 64 * 3.0); }),
    "Middles, log: entry k at 10^(log10 lo + t (log10 hi - log10 lo))");
  const auto linear = vtkPBVRColorTable::Sample(logLut, 64, vtkPBVRColorTable::Middles, false, 4);
  Check(!linear.Log, "without log spacing a log table is spaced linearly");

  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
