// Sharing the cylindrical solver's per-harmonic records over MPI ranks.
#include "diskgrav/mpi_harmonic_exchange.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>

#include "diskgrav/mpi_session.hpp"

namespace diskgrav {

MpiHarmonicExchange::MpiHarmonicExchange(MPI_Comm comm) : comm_(comm) {
  rank_ = comm_.rank();
  size_ = comm_.size();
  counts_.resize(size_);
  displs_.resize(size_);
  cursor_.resize(size_);
}

void MpiHarmonicExchange::share(double* data, std::size_t width, const std::vector<int>& owner) {
  const std::size_t n = owner.size();
  if (n * width > static_cast<std::size_t>(INT_MAX)) throw std::length_error("harmonic records exceed MPI's int counts");
  std::fill(counts_.begin(), counts_.end(), 0);
  for (int p : owner) counts_[p] += static_cast<int>(width);
  for (int p = 0, at = 0; p < size_; ++p) {
    displs_[p] = at;
    at += counts_[p];
  }
  send_.resize(std::max(send_.size(), static_cast<std::size_t>(counts_[rank_])));
  receive_.resize(std::max(receive_.size(), n * width));
  std::size_t at = 0;
  for (std::size_t m = 0; m < n; ++m)
    if (owner[m] == rank_) at = std::copy_n(data + m * width, width, send_.begin() + at) - send_.begin();
  MPI_Allgatherv(send_.data(), counts_[rank_], MPI_DOUBLE, receive_.data(), counts_.data(), displs_.data(), MPI_DOUBLE,
                 comm_.get());
  // Rank p's records arrive at displs_[p] in m order: walk the owners once, a cursor per rank.
  std::copy(displs_.begin(), displs_.end(), cursor_.begin());
  for (std::size_t m = 0; m < n; ++m) {
    const int p = owner[m];
    std::copy_n(receive_.begin() + cursor_[p], width, data + m * width);
    cursor_[p] += static_cast<int>(width);
  }
}

}  // namespace diskgrav
