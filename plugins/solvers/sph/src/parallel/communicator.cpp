#include "parallel/communicator.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace cmd::sph {

namespace {
MPI_Comm c_of(int f) { return MPI_Comm_f2c(static_cast<MPI_Fint>(f)); }
Communicator::ExchangeTotals totals;
}  // namespace

Communicator::Communicator(int comm_f) : serial_(false), comm_f_(comm_f) {
    MPI_Comm_rank(c_of(comm_f_), &rank_);
    MPI_Comm_size(c_of(comm_f_), &size_);
}

Communicator Communicator::world() { return Communicator(static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD))); }

#define CMD_REDUCE1(T, MT, OP)                                                  \
    if (serial_) return v;                                                      \
    T r{};                                                                      \
    MPI_Allreduce(&v, &r, 1, MT, OP, c_of(comm_f_));                            \
    return r;

double Communicator::sum(double v) const { CMD_REDUCE1(double, MPI_DOUBLE, MPI_SUM) }
double Communicator::max(double v) const { CMD_REDUCE1(double, MPI_DOUBLE, MPI_MAX) }
double Communicator::min(double v) const { CMD_REDUCE1(double, MPI_DOUBLE, MPI_MIN) }
std::uint64_t Communicator::sum(std::uint64_t v) const { CMD_REDUCE1(std::uint64_t, MPI_UINT64_T, MPI_SUM) }
std::int64_t Communicator::max(std::int64_t v) const { CMD_REDUCE1(std::int64_t, MPI_INT64_T, MPI_MAX) }
#undef CMD_REDUCE1

#define CMD_REDUCEV(MT, OP)                                                                         \
    if (serial_ || v.empty()) return;                                                               \
    MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MT, OP, c_of(comm_f_));

void Communicator::sum(std::vector<double>& v) const { CMD_REDUCEV(MPI_DOUBLE, MPI_SUM) }
void Communicator::max(std::vector<double>& v) const { CMD_REDUCEV(MPI_DOUBLE, MPI_MAX) }
void Communicator::min(std::vector<double>& v) const { CMD_REDUCEV(MPI_DOUBLE, MPI_MIN) }
void Communicator::sum(std::vector<std::uint64_t>& v) const { CMD_REDUCEV(MPI_UINT64_T, MPI_SUM) }
#undef CMD_REDUCEV

std::vector<std::uint64_t> Communicator::allgather(std::uint64_t v) const {
    std::vector<std::uint64_t> all(static_cast<std::size_t>(size_), v);
    if (!serial_) MPI_Allgather(&v, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, c_of(comm_f_));
    return all;
}

std::uint64_t Communicator::exscan(std::uint64_t v) const {
    if (serial_) return 0;
    std::uint64_t r = 0;
    MPI_Exscan(&v, &r, 1, MPI_UINT64_T, MPI_SUM, c_of(comm_f_));
    return rank_ == 0 ? 0 : r;
}

void Communicator::broadcast(std::string& s, int root) const {
    if (serial_) return;
    unsigned long long n = s.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, c_of(comm_f_));
    s.resize(n);
    if (n) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, c_of(comm_f_));
}

std::vector<double> Communicator::allgather(const double* v, std::size_t n) const {
    std::vector<double> all(n * static_cast<std::size_t>(size_));
    if (serial_) {
        std::copy(v, v + n, all.begin());
        return all;
    }
    MPI_Allgather(v, static_cast<int>(n), MPI_DOUBLE, all.data(), static_cast<int>(n), MPI_DOUBLE, c_of(comm_f_));
    return all;
}

namespace {
std::size_t max_message_bytes = static_cast<std::size_t>(std::numeric_limits<int>::max());
constexpr int kCountTag = 7301, kDataTag = 7302;  // the exchange's own tags on the solver's communicator

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Posts the receives or sends of `bytes` bytes at `at` with `peer`, in
// messages of at most max_message_bytes (MPI keeps messages between two ranks
// with one tag in order, so the pieces arrive where they were sent from).
void post_pieces(bool receive, char* at, std::size_t bytes, int peer, MPI_Comm c, std::vector<MPI_Request>& req) {
    for (std::size_t off = 0; off < bytes; off += max_message_bytes) {
        const int n = static_cast<int>(std::min(max_message_bytes, bytes - off));
        req.emplace_back();
        if (receive)
            MPI_Irecv(at + off, n, MPI_BYTE, peer, kDataTag, c, &req.back());
        else
            MPI_Isend(at + off, n, MPI_BYTE, peer, kDataTag, c, &req.back());
    }
}

// The data transfer once both ends know the counts: per peer k, sc[k] bytes
// from `send` (consecutive in peer order) and rc[k] bytes into the result.
std::vector<char> transfer(const std::vector<char>& send, const std::vector<std::size_t>& sc,
                           const std::vector<std::size_t>& rc, const std::vector<int>& peers, int me, MPI_Comm c) {
    std::size_t nr = 0;
    for (std::size_t v : rc) nr += v;
    std::vector<char> recv(nr);
    std::vector<MPI_Request> req;
    std::size_t so = 0, ro = 0, own_s = 0, own_r = 0, own_n = 0;
    for (std::size_t k = 0; k < peers.size(); ++k) {
        if (peers[k] == me) {
            own_s = so, own_r = ro, own_n = sc[k];
        } else {
            post_pieces(true, recv.data() + ro, rc[k], peers[k], c, req);
            post_pieces(false, const_cast<char*>(send.data()) + so, sc[k], peers[k], c, req);
            totals.bytes_sent += sc[k];
            ++totals.messages;
        }
        so += sc[k], ro += rc[k];
    }
    if (own_n) std::memcpy(recv.data() + own_r, send.data() + own_s, own_n);
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    return recv;
}
}  // namespace

std::size_t Communicator::max_message() { return max_message_bytes; }
void Communicator::set_max_message(std::size_t bytes) {
    max_message_bytes = std::clamp<std::size_t>(bytes, 1, static_cast<std::size_t>(std::numeric_limits<int>::max()));
}

std::vector<char> Communicator::exchange(const std::vector<char>& send, const std::vector<std::size_t>& counts,
                                         const std::vector<int>& peers, std::vector<std::size_t>* from) const {
    const auto t0 = std::chrono::steady_clock::now();
    ++totals.calls;
    std::vector<std::size_t> rc(peers.size(), 0);
    if (serial_) {
        // Only this rank can be a peer.
        if (from) *from = std::vector<std::size_t>(peers.size(), send.size());
        return send;
    }
    // The counts, 64-bit, with every peer (this rank's own is its own).
    std::vector<std::uint64_t> out(counts.begin(), counts.end()), in(peers.size(), 0);
    std::vector<MPI_Request> req;
    req.reserve(2 * peers.size());
    for (std::size_t k = 0; k < peers.size(); ++k) {
        if (peers[k] == rank_) {
            in[k] = out[k];
            continue;
        }
        req.emplace_back();
        MPI_Irecv(&in[k], 1, MPI_UINT64_T, peers[k], kCountTag, c_of(comm_f_), &req.back());
        req.emplace_back();
        MPI_Isend(&out[k], 1, MPI_UINT64_T, peers[k], kCountTag, c_of(comm_f_), &req.back());
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    for (std::size_t k = 0; k < peers.size(); ++k) rc[k] = static_cast<std::size_t>(in[k]);
    std::vector<char> recv = transfer(send, counts, rc, peers, rank_, c_of(comm_f_));
    if (from) *from = std::move(rc);
    totals.seconds += since(t0);
    return recv;
}

std::vector<char> Communicator::exchange(const std::vector<char>& send, const std::vector<std::size_t>& counts,
                                         std::vector<std::size_t>* from) const {
    const std::size_t P = static_cast<std::size_t>(size_);
    const auto t0 = std::chrono::steady_clock::now();
    ++totals.calls;
    if (serial_) {
        if (from) *from = {send.size()};
        return send;
    }
    std::vector<std::uint64_t> sc(counts.begin(), counts.end()), rc(P, 0);
    MPI_Alltoall(sc.data(), 1, MPI_UINT64_T, rc.data(), 1, MPI_UINT64_T, c_of(comm_f_));
    // Only the ranks with something to send or receive take part (and this
    // rank, for its own part).
    std::vector<int> peers;
    std::vector<std::size_t> ps, pr;
    for (std::size_t r = 0; r < P; ++r)
        if (sc[r] || rc[r] || static_cast<int>(r) == rank_) {
            peers.push_back(static_cast<int>(r));
            ps.push_back(static_cast<std::size_t>(sc[r]));
            pr.push_back(static_cast<std::size_t>(rc[r]));
        }
    std::vector<char> recv = transfer(send, ps, pr, peers, rank_, c_of(comm_f_));
    if (from) from->assign(rc.begin(), rc.end());
    totals.seconds += since(t0);
    return recv;
}

Communicator::ExchangeTotals Communicator::exchange_totals() { return totals; }

void Communicator::barrier() const {
    if (!serial_) MPI_Barrier(c_of(comm_f_));
}

std::string Communicator::first_error(const std::string& local) const {
    if (serial_) return local;
    int mine = local.empty() ? size_ : rank_, first = size_;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c_of(comm_f_));
    if (first == size_) return {};
    std::string msg = local;
    broadcast(msg, first);
    return msg;
}

void Communicator::abort(int code) const {
    if (serial_) std::exit(code);
    MPI_Abort(c_of(comm_f_), code);
    std::exit(code);
}

}  // namespace cmd::sph
