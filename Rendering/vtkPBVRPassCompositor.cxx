#include "vtkPBVRPassCompositor.h"

#include "pbvr_composite.h"

#include "vtkCommunicator.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"

#include "vtkLogger.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace
{
constexpr int Tag = 0x5042; /* "PB" */

/* Sends counts[k] values of `send` (rank 0's first, then rank 1's, ...)
 * to rank k, and receives into recv what every rank sent this one, in
 * rank order (from[k] values from rank k): a direct send, each rank's
 * messages posted without blocking, then received in turn; the counts
 * travel first, in one all-gather. */
template <typename T>
bool Exchange(vtkMultiProcessController* c, const T* send, const std::vector<int64_t>& counts,
  std::vector<T>& recv, std::vector<int64_t>& from)
{
  const int P = c->GetNumberOfProcesses(), me = c->GetLocalProcessId();
  std::vector<long long> mine(counts.begin(), counts.end()), all(static_cast<size_t>(P) * P);
  c->AllGather(mine.data(), all.data(), P);
  std::vector<int64_t> at(P + 1, 0), out(P + 1, 0);
  from.assign(P, 0);
  for (int k = 0; k < P; k++)
  {
    from[k] = all[static_cast<size_t>(k) * P + me];
    at[k + 1] = at[k] + from[k];
    out[k + 1] = out[k] + counts[k];
  }
  recv.resize(static_cast<size_t>(at[P]));
  std::copy(send + out[me], send + out[me + 1], recv.data() + at[me]);
  auto mpi = vtkMPIController::SafeDownCast(c);
  if (!mpi)
    return P == 1;
  std::vector<vtkMPICommunicator::Request> sent(P);
  for (int s = 1; s < P; s++)
  {
    const int to = (me + s) % P;
    if (counts[to] > 0)
      mpi->NoBlockSend(reinterpret_cast<const unsigned char*>(send + out[to]),
        static_cast<int>(counts[to] * int64_t(sizeof(T))), to, Tag, sent[to]);
  }
  for (int s = 1; s < P; s++)
  {
    const int k = (me - s + P) % P;
    if (from[k] > 0)
      c->Receive(reinterpret_cast<unsigned char*>(recv.data() + at[k]),
        static_cast<vtkIdType>(from[k] * int64_t(sizeof(T))), k, Tag);
  }
  for (int s = 1; s < P; s++)
    if (counts[(me + s) % P] > 0)
      sent[(me + s) % P].Wait();
  return true;
}

/* One pixel's composited sums, on its way to the rank that shows it. */
struct Shown
{
  uint32_t Pixel;
  float Sum[4];
  float Depth;
};
}

vtkPBVRPassCompositor::vtkPBVRPassCompositor(vtkMultiProcessController* c)
  : Controller(c)
{
  this->Rank = c->GetLocalProcessId();
  this->Ranks = c->GetNumberOfProcesses();
}

bool vtkPBVRPassCompositor::ShareScene(const float* depth, size_t pixels)
{
  /* The depth's bits (a non-negative float's order as the float's) above
   * the rank: the minimum is the nearest scene and, on a tie, the lowest
   * rank. */
  std::vector<unsigned long long> key(pixels), nearest(pixels);
  for (size_t q = 0; q < pixels; q++)
  {
    const float d = std::min(std::max(depth[q], 0.0f), 1.0f);
    uint32_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    key[q] = (static_cast<unsigned long long>(bits) << 32) | static_cast<uint32_t>(this->Rank);
  }
  if (!this->Controller->AllReduce(
        key.data(), nearest.data(), static_cast<vtkIdType>(pixels), vtkCommunicator::MIN_OP))
    return false;
  this->Nearest.resize(pixels);
  this->Owner.resize(pixels);
  for (size_t q = 0; q < pixels; q++)
  {
    const uint32_t bits = static_cast<uint32_t>(nearest[q] >> 32);
    std::memcpy(&this->Nearest[q], &bits, sizeof bits);
    this->Owner[q] = static_cast<int32_t>(nearest[q] & 0xFFFFFFFFu);
  }
  return true;
}

void vtkPBVRPassCompositor::KeepShown(float* sum, float* depth_sum) const
{
  for (size_t q = 0; q < this->Owner.size(); q++)
    if (this->Owner[q] != this->Rank)
    {
      std::fill(sum + 4 * q, sum + 4 * q + 4, 0.0f);
      depth_sum[q] = 0.0f;
    }
}

int vtkPBVRPassCompositor::Composite(pbvr_splat_workspace* ws, pbvr_splat_view view,
  const pbvr_splat_block* blocks, int nblocks, int passes, int threads, int64_t held,
  float* sum, float* depth_sum, int64_t* drawn)
{
  vtkMultiProcessController* c = this->Controller;
  const int P = this->Ranks, me = this->Rank;
  const int64_t pixels = static_cast<int64_t>(view.width) * view.height;
  std::fill(sum, sum + 4 * pixels, 0.0f);
  std::fill(depth_sum, depth_sum + pixels, 0.0f);
  *drawn = 0;
  this->LastHitsSent = 0;
  view.scene_depth = this->Nearest.data();

  /* This rank composites the band [lo, hi) of every pass. A batch of
   * passes is drawn, sent and composited at a time: its hits drawn, sorted
   * and received stay under 256 MiB on every rank whatever the passes hit
   * (a pass keeps at most one hit a pixel). */
  const int64_t lo = pbvr_band_start(me, pixels, P), hi = pbvr_band_start(me + 1, pixels, P);
  pbvr_composite* band = pbvr_composite_new(lo, hi);
  const int64_t budget = int64_t(256) << 20;
  const int batch = static_cast<int>(std::max<int64_t>(1,
    std::min<int64_t>(passes, budget / std::max<int64_t>(1, 3 * pixels * int64_t(sizeof(pbvr_splat_hit))))));
  this->LastBatch = batch;
  const int64_t fixed = (band ? pbvr_composite_bytes(band) : 0) +
    pixels * int64_t(sizeof(unsigned long long) * 2 + sizeof(float) + sizeof(int32_t));
  int64_t peak = fixed;
  int ok = band != nullptr;
  using Clock = std::chrono::steady_clock;
  double seconds[5] = { 0, 0, 0, 0, 0 }; /* draw, sort, exchange, composite, shown */
  auto lap = [&seconds](int k, Clock::time_point& t) {
    const Clock::time_point now = Clock::now();
    seconds[k] += std::chrono::duration<double>(now - t).count();
    t = now;
  };
  Clock::time_point t = Clock::now();
  for (int first = 0; first < passes; first += batch)
  {
    pbvr_splat_hit* hits = nullptr;
    int64_t n = 0, particles = 0;
    if (ok && pbvr_splat_hits(ws, &view, blocks, nblocks, first, batch, threads, &hits, &n, &particles) != 0)
      ok = 0;
    lap(0, t);
    *drawn += particles;
    /* Every rank goes on with the batch (the exchange is collective); a
     * rank out of memory sends nothing and says so at the end. */
    std::vector<pbvr_splat_hit> sorted(static_cast<size_t>(ok ? n : 0)), recv;
    std::vector<int64_t> counts(P, 0), from;
    if (ok && n > 0)
    {
      pbvr_hits_by_band(hits, n, pixels, P, sorted.data(), counts.data());
      this->LastHitsSent += n - counts[me];
    }
    free(hits);
    lap(1, t);
    Exchange(c, sorted.data(), counts, recv, from);
    lap(2, t);
    std::vector<const pbvr_splat_hit*> lists(P);
    int64_t at = 0;
    for (int k = 0; k < P; k++)
    {
      lists[k] = recv.data() + at;
      at += from[k];
    }
    peak = std::max(peak, fixed + (2 * n + static_cast<int64_t>(recv.size())) * int64_t(sizeof(pbvr_splat_hit)));
    if (ok)
      pbvr_composite_add(band, lists.data(), from.data(), P);
    lap(3, t);
  }
  /* Whether every rank composited, and the most any held. */
  double mine[3] = { ok ? 0.0 : 1.0, static_cast<double>(peak), static_cast<double>(held) }, most[3];
  c->AllReduce(mine, most, 3, vtkCommunicator::MAX_OP);
  const bool all = most[0] == 0.0;
  long long heldHere = held, heldAll = 0;
  c->AllReduce(&heldHere, &heldAll, 1, vtkCommunicator::SUM_OP);
  this->TotalHeld = heldAll;

  /* The band's pixels that passes hit, to the ranks that show them. */
  std::vector<std::vector<Shown>> byOwner(P);
  for (int64_t q = lo; all && q < hi; q++)
  {
    Shown s;
    s.Pixel = static_cast<uint32_t>(q);
    if (pbvr_composite_sums(band, q, s.Sum, &s.Depth) > 0)
      byOwner[this->Owner[q]].push_back(s);
  }
  pbvr_composite_free(band);
  std::vector<Shown> shown, received;
  std::vector<int64_t> counts(P), from;
  for (int k = 0; k < P; k++)
  {
    counts[k] = static_cast<int64_t>(byOwner[k].size());
    shown.insert(shown.end(), byOwner[k].begin(), byOwner[k].end());
  }
  byOwner.clear();
  Exchange(c, shown.data(), counts, received, from);
  for (const Shown& s : received)
  {
    std::copy(s.Sum, s.Sum + 4, sum + 4 * int64_t(s.Pixel));
    depth_sum[s.Pixel] = s.Depth;
  }
  peak = std::max(peak, fixed + static_cast<int64_t>((shown.size() + received.size()) * sizeof(Shown)));
  lap(4, t);
  vtkVLog(vtkLogger::VERBOSITY_TRACE,
    "vtkPBVRPassCompositor: " << passes << " passes in batches of " << batch << ", " << *drawn
                              << " particles, " << this->LastHitsSent << " hits sent: draw "
                              << seconds[0] << " s, sort " << seconds[1] << " s, exchange "
                              << seconds[2] << " s, composite " << seconds[3] << " s, shown "
                              << seconds[4] << " s");
  this->LastBytes = peak;
  this->MostBytes = static_cast<int64_t>(most[1]);
  this->MostHeld = static_cast<int64_t>(most[2]);
  return all ? 0 : -1;
}
