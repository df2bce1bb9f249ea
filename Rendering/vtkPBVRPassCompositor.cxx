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

/* One pixel's composited sums, on their way to the rank that shows it: as
 * pbvr_splat writes them (Store into sum and depth_sum), or exact (into
 * the exact sums progressive passes add to). */
struct Shown
{
  uint32_t Pixel;
  float Sum[4];
  float Depth;
  bool Take(const pbvr_composite* band, int64_t q)
  {
    return pbvr_composite_sums(band, q, this->Sum, &this->Depth) > 0;
  }
};

struct ShownExact
{
  uint32_t Pixel;
  uint64_t Exact[PBVR_SPLAT_EXACT];
  bool Take(const pbvr_composite* band, int64_t q)
  {
    const uint64_t* e = pbvr_composite_exact(band, q);
    std::copy(e, e + PBVR_SPLAT_EXACT, this->Exact);
    return e[3] > 0;
  }
};

/* The composited pixels [lo, hi) of this rank's band that passes hit, sent
 * to the ranks that show them (owner), and those this rank shows received
 * and handed to store (collective: every rank calls it). Returns the bytes
 * the pixels took on their way. */
template <typename S, typename Store>
int64_t SendShown(vtkMultiProcessController* c, const std::vector<int32_t>& owner,
  const pbvr_composite* band, int64_t lo, int64_t hi, Store store)
{
  const int P = c->GetNumberOfProcesses();
  std::vector<std::vector<S>> byOwner(P);
  for (int64_t q = lo; q < hi; q++)
  {
    S s;
    s.Pixel = static_cast<uint32_t>(q);
    if (s.Take(band, q))
      byOwner[owner[q]].push_back(s);
  }
  std::vector<S> shown, received;
  std::vector<int64_t> counts(P), from;
  for (int k = 0; k < P; k++)
  {
    counts[k] = static_cast<int64_t>(byOwner[k].size());
    shown.insert(shown.end(), byOwner[k].begin(), byOwner[k].end());
  }
  byOwner.clear();
  Exchange(c, shown.data(), counts, received, from);
  for (const S& s : received)
    store(s);
  return static_cast<int64_t>((shown.size() + received.size()) * sizeof(S));
}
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

namespace
{
using Clock = std::chrono::steady_clock;

/* Where a Composite's time goes: draw, sort, exchange, composite, shown. */
struct Laps
{
  double Seconds[5] = { 0, 0, 0, 0, 0 };
  Clock::time_point T = Clock::now();
  void Lap(int k)
  {
    const Clock::time_point now = Clock::now();
    this->Seconds[k] += std::chrono::duration<double>(now - this->T).count();
    this->T = now;
  }
};

/* The batches of one Composite: each batch of passes drawn as this rank's
 * hits, sorted by band, exchanged, and the hits of this rank's band
 * composited. Every rank goes on with every batch (the exchange is
 * collective); a rank out of memory (Ok 0) sends nothing and says so at
 * the end. */
struct PassBatches
{
  vtkMultiProcessController* Controller;
  int Rank, Ranks;
  int64_t Pixels;
  pbvr_splat_workspace* Workspace;
  const pbvr_splat_view* View;
  const pbvr_splat_block* Blocks;
  int NumberOfBlocks, Threads;
  pbvr_composite* Band;
  int Ok;
  int64_t Drawn = 0, HitsSent = 0;
  int64_t MostHitBytes = 0; /* the hits drawn, sorted and received at once */
  Laps Time;

  void Composite(int first, int count)
  {
    const int P = this->Ranks;
    pbvr_splat_hit* hits = nullptr;
    int64_t n = 0, particles = 0;
    if (this->Ok && pbvr_splat_hits(this->Workspace, this->View, this->Blocks,
                      this->NumberOfBlocks, first, count, this->Threads, &hits, &n, &particles) != 0)
      this->Ok = 0;
    this->Time.Lap(0);
    this->Drawn += particles;
    std::vector<pbvr_splat_hit> sorted(static_cast<size_t>(this->Ok ? n : 0)), recv;
    std::vector<int64_t> counts(P, 0), from;
    if (this->Ok && n > 0)
    {
      pbvr_hits_by_band(hits, n, this->Pixels, P, sorted.data(), counts.data());
      this->HitsSent += n - counts[this->Rank];
    }
    free(hits);
    this->Time.Lap(1);
    Exchange(this->Controller, sorted.data(), counts, recv, from);
    this->Time.Lap(2);
    std::vector<const pbvr_splat_hit*> lists(P);
    int64_t at = 0;
    for (int k = 0; k < P; k++)
    {
      lists[k] = recv.data() + at;
      at += from[k];
    }
    this->MostHitBytes = std::max(this->MostHitBytes,
      (2 * n + static_cast<int64_t>(recv.size())) * int64_t(sizeof(pbvr_splat_hit)));
    if (this->Ok)
      pbvr_composite_add(this->Band, lists.data(), from.data(), P);
    this->Time.Lap(3);
  }
};
}

int vtkPBVRPassCompositor::Composite(pbvr_splat_workspace* ws, pbvr_splat_view view,
  const pbvr_splat_block* blocks, int nblocks, int passes, int threads, int64_t held,
  float* sum, float* depth_sum, int64_t* drawn)
{
  const int64_t pixels = static_cast<int64_t>(view.width) * view.height;
  std::fill(sum, sum + 4 * pixels, 0.0f);
  std::fill(depth_sum, depth_sum + pixels, 0.0f);
  const int64_t lo = pbvr_band_start(this->Rank, pixels, this->Ranks),
                hi = pbvr_band_start(this->Rank + 1, pixels, this->Ranks);
  pbvr_composite* band = pbvr_composite_new(lo, hi);
  const int rc = this->CompositeBand(
    band, ws, view, blocks, nblocks, passes, threads, held, drawn, sum, depth_sum, nullptr);
  pbvr_composite_free(band);
  return rc;
}

void vtkPBVRPassCompositor::RestartSums()
{
  pbvr_composite_free(this->Kept);
  this->Kept = nullptr;
  this->KeptPixels = 0;
}

vtkPBVRPassCompositor::~vtkPBVRPassCompositor()
{
  this->RestartSums();
}

int vtkPBVRPassCompositor::CompositeMore(pbvr_splat_workspace* ws, pbvr_splat_view view,
  const pbvr_splat_block* blocks, int nblocks, int passes, int threads, int64_t held,
  uint64_t* exact, int64_t* drawn)
{
  const int64_t pixels = static_cast<int64_t>(view.width) * view.height;
  if (!this->Kept || this->KeptPixels != pixels)
  {
    this->RestartSums();
    this->Kept = pbvr_composite_new(pbvr_band_start(this->Rank, pixels, this->Ranks),
      pbvr_band_start(this->Rank + 1, pixels, this->Ranks));
    this->KeptPixels = pixels;
  }
  const int rc = this->CompositeBand(
    this->Kept, ws, view, blocks, nblocks, passes, threads, held, drawn, nullptr, nullptr, exact);
  if (rc != 0)
    this->RestartSums();
  return rc;
}

double vtkPBVRPassCompositor::SharedPercentile(
  const std::vector<double>& values, double percentile, size_t* n)
{
  vtkMultiProcessController* c = this->Controller;
  const vtkIdType mine = static_cast<vtkIdType>(values.size());
  std::vector<vtkIdType> counts(this->Ranks), offsets(this->Ranks, 0);
  c->AllGather(&mine, counts.data(), 1);
  for (int k = 1; k < this->Ranks; k++)
    offsets[k] = offsets[k - 1] + counts[k - 1];
  std::vector<double> all(static_cast<size_t>(offsets.back() + counts.back()));
  c->AllGatherV(values.data(), all.data(), mine, counts.data(), offsets.data());
  *n = all.size();
  return pbvr_splat_percentile(all.data(), all.size(), percentile);
}

/* Passes 0 .. passes - 1 of this rank's blocks composited into band, and
 * the pixels this rank shows received: as pbvr_splat's sums (sum and
 * depth_sum, zero elsewhere) or as the band's exact sums (exact, left
 * elsewhere). */
int vtkPBVRPassCompositor::CompositeBand(pbvr_composite* band, pbvr_splat_workspace* ws,
  pbvr_splat_view view, const pbvr_splat_block* blocks, int nblocks, int passes, int threads,
  int64_t held, int64_t* drawn, float* sum, float* depth_sum, uint64_t* exact)
{
  vtkMultiProcessController* c = this->Controller;
  const int P = this->Ranks, me = this->Rank;
  const int64_t pixels = static_cast<int64_t>(view.width) * view.height;
  *drawn = 0;
  this->LastHitsSent = 0;
  view.scene_depth = this->Nearest.data();

  /* This rank composites the band [lo, hi) of every pass. A batch of
   * passes is drawn, sent and composited at a time: its hits drawn, sorted
   * and received stay under 256 MiB on every rank whatever the passes hit
   * (a pass keeps at most one hit a pixel). */
  const int64_t lo = pbvr_band_start(me, pixels, P), hi = pbvr_band_start(me + 1, pixels, P);
  const int64_t budget = int64_t(256) << 20;
  const int batch = static_cast<int>(std::max<int64_t>(1,
    std::min<int64_t>(passes, budget / std::max<int64_t>(1, 3 * pixels * int64_t(sizeof(pbvr_splat_hit))))));
  this->LastBatch = batch;
  const int64_t fixed = (band ? pbvr_composite_bytes(band) : 0) +
    pixels * int64_t(sizeof(unsigned long long) * 2 + sizeof(float) + sizeof(int32_t));
  PassBatches run{ c, me, P, pixels, ws, &view, blocks, nblocks, threads, band, band != nullptr };
  for (int first = 0; first < passes; first += batch)
    run.Composite(first, std::min(batch, passes - first));
  *drawn = run.Drawn;
  this->LastHitsSent = run.HitsSent;
  int64_t peak = fixed + run.MostHitBytes;
  const int ok = run.Ok;
  /* Whether every rank composited, and the most any held. */
  double mine[3] = { ok ? 0.0 : 1.0, static_cast<double>(peak), static_cast<double>(held) }, most[3];
  c->AllReduce(mine, most, 3, vtkCommunicator::MAX_OP);
  const bool all = most[0] == 0.0;
  long long heldHere = held, heldAll = 0;
  c->AllReduce(&heldHere, &heldAll, 1, vtkCommunicator::SUM_OP);
  this->TotalHeld = heldAll;

  /* The band's pixels that passes hit, to the ranks that show them. */
  const int64_t to = all ? hi : lo;
  const int64_t shownBytes = exact
    ? SendShown<ShownExact>(c, this->Owner, band, lo, to,
        [exact](const ShownExact& s) {
          std::copy(s.Exact, s.Exact + PBVR_SPLAT_EXACT, exact + PBVR_SPLAT_EXACT * int64_t(s.Pixel));
        })
    : SendShown<Shown>(c, this->Owner, band, lo, to, [sum, depth_sum](const Shown& s) {
        std::copy(s.Sum, s.Sum + 4, sum + 4 * int64_t(s.Pixel));
        depth_sum[s.Pixel] = s.Depth;
      });
  peak = std::max(peak, fixed + shownBytes);
  run.Time.Lap(4);
  vtkVLog(vtkLogger::VERBOSITY_TRACE,
    "vtkPBVRPassCompositor: " << passes << " passes in batches of " << batch << ", " << *drawn
                              << " particles, " << this->LastHitsSent << " hits sent: draw "
                              << run.Time.Seconds[0] << " s, sort " << run.Time.Seconds[1]
                              << " s, exchange " << run.Time.Seconds[2] << " s, composite "
                              << run.Time.Seconds[3] << " s, shown " << run.Time.Seconds[4] << " s");
  this->LastBytes = peak;
  this->MostBytes = static_cast<int64_t>(most[1]);
  this->MostHeld = static_cast<int64_t>(most[2]);
  return all ? 0 : -1;
}
