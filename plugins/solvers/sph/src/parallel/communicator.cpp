#include "parallel/communicator.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdlib>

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

std::vector<char> Communicator::exchange(const std::vector<char>& send, const std::vector<std::size_t>& counts,
                                         std::vector<std::size_t>* from) const {
    const std::size_t P = static_cast<std::size_t>(size_);
    const auto t0 = std::chrono::steady_clock::now();
    ++totals.calls;
    if (serial_) {
        if (from) *from = {send.size()};
        return send;
    }
    std::vector<int> sc(P), rc(P), sd(P), rd(P);
    for (std::size_t r = 0; r < P; ++r) sc[r] = static_cast<int>(counts[r]);
    MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, c_of(comm_f_));
    std::size_t ns = 0, nr = 0;
    for (std::size_t r = 0; r < P; ++r) {
        sd[r] = static_cast<int>(ns), ns += static_cast<std::size_t>(sc[r]);
        rd[r] = static_cast<int>(nr), nr += static_cast<std::size_t>(rc[r]);
    }
    std::vector<char> recv(nr);
    MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_BYTE, recv.data(), rc.data(), rd.data(), MPI_BYTE,
                  c_of(comm_f_));
    if (from) {
        from->resize(P);
        for (std::size_t r = 0; r < P; ++r) (*from)[r] = static_cast<std::size_t>(rc[r]);
    }
    totals.bytes_sent += ns - static_cast<std::size_t>(sc[static_cast<std::size_t>(rank_)]);
    totals.messages += P - 1;
    totals.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
