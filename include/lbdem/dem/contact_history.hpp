#pragma once
// Per-contact histories of a law's slots (tangential spring, rolling spring, twisting angle), one
// staggered array per slot that keeps one (a slot with NoHistory stores nothing), indexed like
// the neighbour list's pairs or the particle–wall slots.
#include <cstddef>
#include <type_traits>

#include "lbdem/core/types.hpp"
#include "lbdem/dem/contact/slot.hpp"
#include "lbdem/dem/soa_array.hpp"

namespace lbdem::dem {

namespace detail {
/// What a NoHistory slot is handed: nothing is stored.
inline constinit NoHistory no_history{};

/// Entry k of a history array (the shared empty history for a slot that keeps none).
template <class H>
inline H& history_at(H* base, std::size_t k) {
  if constexpr (std::is_same_v<H, NoHistory>)
    return no_history;
  else
    return base[k];
}
template <class H>
inline H zero_history() {
  H h{};
  clear_history(h);
  return h;
}
}  // namespace detail

template <class Law, Real T, int D>
struct ContactHistories {
  using tangential_type = typename Law::template tangential_history<T, D>;
  using rolling_type = typename Law::template rolling_history<T, D>;
  using twisting_type = typename Law::template twisting_history<T, D>;

  SoaArray<tangential_type> tangential;
  SoaArray<rolling_type> rolling;
  SoaArray<twisting_type> twisting;

  /// n fresh (zero) histories.
  void assign(std::size_t n) { fill(tangential, n), fill(rolling, n), fill(twisting, n); }
  /// Entry b takes old's entry a (a pair kept across a neighbour-list rebuild).
  void carry(const ContactHistories& old, std::size_t a, std::size_t b) {
    if constexpr (kept<tangential_type>) tangential[b] = old.tangential[a];
    if constexpr (kept<rolling_type>) rolling[b] = old.rolling[a];
    if constexpr (kept<twisting_type>) twisting[b] = old.twisting[a];
  }
  /// Entry k back to the start of a contact.
  void clear(std::size_t k) {
    if constexpr (kept<tangential_type>) detail::clear_history(tangential[k]);
    if constexpr (kept<rolling_type>) detail::clear_history(rolling[k]);
    if constexpr (kept<twisting_type>) detail::clear_history(twisting[k]);
  }
  void clear() { tangential.clear(), rolling.clear(), twisting.clear(); }
  void swap(ContactHistories& o) {
    tangential.swap(o.tangential), rolling.swap(o.rolling), twisting.swap(o.twisting);
  }

 private:
  template <class H>
  static constexpr bool kept = !std::is_same_v<H, NoHistory>;
  template <class H>
  static void fill(SoaArray<H>& a, std::size_t n) {
    if constexpr (kept<H>) a.assign(n, detail::zero_history<H>());
  }
};

}  // namespace lbdem::dem
