#pragma once
// The solver's view of MPI outside the halo and migration: rank, size and the
// few reductions the run needs (counts, dt, hazard maps, error agreement).
// Default-constructed it is serial: one rank, no MPI call at all, so unit
// tests drive the solver without MPI_Init. Only the files of src/parallel/
// include <mpi.h>; this header does not.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cmd::sph {

class Communicator {
public:
    Communicator() = default;                 // serial
    explicit Communicator(int comm_f);        // an MPI communicator by its Fortran handle (SolverContext::mpi_comm_f)
    static Communicator world();              // MPI_COMM_WORLD; MPI must be initialised

    bool serial() const { return serial_; }
    int rank() const { return rank_; }
    int size() const { return size_; }
    int comm_f() const { return comm_f_; }

    double sum(double v) const;
    double max(double v) const;
    double min(double v) const;
    std::uint64_t sum(std::uint64_t v) const;
    std::int64_t max(std::int64_t v) const;
    // Element-wise, in place, over every rank.
    void sum(std::vector<double>& v) const;
    void max(std::vector<double>& v) const;
    void min(std::vector<double>& v) const;
    void sum(std::vector<std::uint64_t>& v) const;
    // One value from every rank, in rank order.
    std::vector<std::uint64_t> allgather(std::uint64_t v) const;
    // Exclusive prefix sum over ranks (rank r gets the sum of ranks 0..r-1).
    std::uint64_t exscan(std::uint64_t v) const;
    void broadcast(std::string& s, int root) const;
    // The personalised exchange of particle records (halo, migration), the
    // one way the solver moves particles between ranks. Point-to-point
    // (MPI_Isend/Irecv): the byte counts first as 64-bit integers, then the
    // data in messages of at most max_message() bytes each, so no MPI count
    // overflows an int however large a transfer is (issue 15 item 6).
    //
    // With the ranks that exchange: `peers` lists them in ascending order
    // without repeats (it may hold this rank, whose part is copied), and the
    // relation is symmetric (q names this rank whenever this rank names q).
    // `send` holds the parts for peers[0], peers[1], ... (`counts[k]` bytes
    // each); returns what the peers sent here, concatenated in the order of
    // `peers`, with the byte count from each in *from.
    std::vector<char> exchange(const std::vector<char>& send, const std::vector<std::size_t>& counts,
                               const std::vector<int>& peers, std::vector<std::size_t>* from) const;
    // Any rank to any rank (start-up and re-balance, where a whole share can
    // move): `counts` per rank (size() of them); the senders are found by an
    // all-to-all of the 64-bit counts, the data then go point-to-point as
    // above between the ranks that have something to send. Returns what
    // every rank sent here in rank order, the byte counts in *from (per rank).
    std::vector<char> exchange(const std::vector<char>& send, const std::vector<std::size_t>& counts,
                               std::vector<std::size_t>* from) const;
    // The largest message exchange() sends in one piece, bytes: INT_MAX.
    // Tests lower it to exercise the splitting with small transfers.
    static std::size_t max_message();
    static void set_max_message(std::size_t bytes);
    // One vector of `n` doubles from every rank, in rank order (n * size()).
    std::vector<double> allgather(const double* v, std::size_t n) const;
    // What this process's exchange() calls did since it started (halo and
    // migration alike): calls, bytes sent to other ranks, messages to other
    // ranks, and the seconds spent inside (waiting for the partners included).
    struct ExchangeTotals {
        std::uint64_t calls = 0, bytes_sent = 0, messages = 0;
        double seconds = 0;
    };
    static ExchangeTotals exchange_totals();
    void barrier() const;
    // Error agreement: every rank passes its own error ("" for none); all get
    // the message of the lowest rank that had one ("" when none had).
    std::string first_error(const std::string& local) const;
    // Ends every rank (an error only this rank saw).
    [[noreturn]] void abort(int code) const;

private:
    bool serial_ = true;
    int rank_ = 0, size_ = 1, comm_f_ = 0;
};

}  // namespace cmd::sph
