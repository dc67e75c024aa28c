// manip8 gate-model driver: runs small PDP-8/I programs on a Verilated gate-level model and
// reports what they did.
//
// The model is the user's checkout of a gate-level PDP-8/I (drovak/verilogpdp, pdp8i/top.v);
// tools/gate/build.sh Verilates it together with this file. Nothing of the model is copied
// here: this file only drives the top-level ports (clock, reset, switches, keys) and reads the
// lights and the signals named in probes.vlt.
//
// Protocol (stdin, one command a line, numbers in octal unless said otherwise):
//   P <id> <start> <sr> <limit> [<conts>]
//                                 begin a case: start address, switch register, a limit in
//                                 model clock ticks (decimal) after START, and how many times
//                                 to press CONT at a halt before reporting (decimal, default 0)
//   W <addr> <word> [<word>...]   initial core, consecutive words from addr (field 0)
//   M <addr>                      also time from the first fetch at addr to the HLT's ("mark":
//                                 ticks, cycles, slow_iots over that span, or null)
//   T                             trace this case (cycle and pulse edges on stderr)
//   S <ticks>                     press STOP this many model clock ticks (decimal) after START
//                                 (the case then ends at the stop, as at a HLT)
//   G                             run the case; one JSON line on stdout
// Core is cleared and the model is power-cleared before every case, so cases are independent.
//
// Result fields: id; halted (RUN clear and core idle before the limit); pc, l, ac, mq, sc, ion
// (the lights after the halt, octal strings); changed ([addr, word] pairs of field-0 core that
// differ from the initial image, octal strings); ticks (model clock ticks, 10 ns each, from the
// start of the first memory cycle after START to the start of the last one, the HLT's fetch);
// cycles (memory cycles started, the HLT's included); tp4 (TP4 pulses over the same span);
// slow_iots (IOTs that ran the IOP timing chain, i.e. stretched their cycle);
// key_to_fetch (ticks from pressing START to the first memory cycle); output ([ticks, code]
// for every character the console printer sent, ticks since the first memory cycle, as the
// model's serial line delivered it).

#include <verilated.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "Vtop.h"
#include "Vtop___024root.h"

static double sim_time = 0;
double sc_time_stamp() { return sim_time; }

namespace {

constexpr int kFieldWords = 4096;
constexpr int kCoreWords = 32768;
// Ticks without a memory cycle, RUN clear, after which the machine counts as halted.
constexpr uint64_t kIdleTicks = 3000;

struct Case {
    std::string id;
    unsigned start = 0200;
    unsigned sr = 0;
    uint64_t limit = 1000000;
    bool trace = false;
    unsigned conts = 0;
    int mark = -1;
    // Ticks after START at which the STOP key is pressed; 0: never.
    uint64_t stop_at = 0;
    std::vector<uint16_t> image = std::vector<uint16_t>(kFieldWords, 0);
};

class Driver {
  public:
    Driver() : top_(new Vtop) {
        top_->clk = 0;
        top_->rst = 1;
        release_keys();
        top_->sr = 0;
        top_->dfsr = 0;
        top_->ifsr = 0;
        top_->data_to_pdp = 0;
        top_->data_to_pdp_strobe = 0;
        top_->swtm = 0;
        top_->eval();
    }
    ~Driver() {
        top_->final();
        delete top_;
    }

    void run(const Case& c) {
        // Power clear, then let the delay lines and the memory timer settle.
        top_->rst = 1;
        release_keys();
        ticks(500);
        top_->rst = 0;
        ticks(1000);
        uint16_t* ram = &top_->rootp->top__DOT__core_mem__DOT__ram[0];
        for (int i = 0; i < kCoreWords; i++) ram[i] = 0;
        for (int i = 0; i < kFieldWords; i++) ram[i] = c.image[i];

        // LOAD ADD with the start address, then the switch register, then START.
        top_->sr = c.start & 07777;
        top_->load_addr = 1;
        ticks(500);
        top_->load_addr = 0;
        ticks(500);
        top_->sr = c.sr & 07777;
        ticks(50);
        top_->start = 1;
        const uint64_t key = now_;
        output_.clear();
        uint64_t first = 0, last = 0, cycles = 0, tp4s = 0, slow_iots = 0;
        bool started = false, halted = false;
        bool marked = false;
        uint64_t mark_start = 0, mark_cycles0 = 0, mark_slow0 = 0;
        unsigned conts = c.conts;
        Edges prev = sample();
        uint64_t key_limit = now_ + 2000;
        uint64_t pressed = key;
        for (;;) {
            tick();
            Edges e = sample();
            if (c.trace) trace(prev, e);
            if (e.mem_start && !prev.mem_start) {
                if (!started) first = now_;
                started = true;
                last = now_;
                cycles++;
            }
            if (e.tp4 && !prev.tp4 && started) tp4s++;
            // The first fetch from the mark address: its cycle began at `last`.
            if (c.mark >= 0 && !marked && started && e.tp1 && !prev.tp1 && e.fetch &&
                top_->ma == static_cast<unsigned>(c.mark)) {
                marked = true;
                mark_start = last;
                mark_cycles0 = cycles - 1;
                mark_slow0 = slow_iots;
            }
            if (top_->data_from_pdp_strobe && started)
                output_.push_back({now_ - first, static_cast<unsigned>(top_->data_from_pdp & 0177)});
            if (e.io_on && !prev.io_on && started) slow_iots++;
            if (e.run || now_ > pressed + 500) {
                top_->start = 0;
                top_->cont = 0;
            }
            // The STOP key, held for as long as a finger would (far longer than any cycle).
            if (c.stop_at != 0) top_->stop = (now_ >= key + c.stop_at && now_ < key + c.stop_at + 1000) ? 1 : 0;
            prev = e;
            if (!started) {
                if (now_ > key_limit) break;
                continue;
            }
            // Halted: RUN is clear and no memory cycle has begun for longer than any
            // instruction's gap between cycles (the longest EAE operation is well under this).
            if (!e.run && now_ - last > kIdleTicks && now_ > pressed + kIdleTicks) {
                if (conts == 0) {
                    halted = true;
                    break;
                }
                // CONT: the program goes on from where it stopped.
                conts--;
                top_->cont = 1;
                pressed = now_;
                key_limit = now_ + 2000;
            }
            if (now_ - first > c.limit) break;
        }
        top_->start = 0;
        top_->cont = 0;
        top_->stop = 0;
        ticks(50);
        mark_ = marked ? Mark{last - mark_start, cycles - mark_cycles0, slow_iots - mark_slow0}
                       : Mark{};
        mark_seen_ = marked;
        report(c, halted, started ? last - first : 0, cycles, tp4s, slow_iots,
               started ? first - key : 0, ram);
    }

  private:
    struct Edges {
        bool run, mem_start, tp1, tp2, tp3, tp4, ts1, ts2, ts3, ts4, iop1, iop2, iop4, io_on,
            eae_run, fetch, defer, execute;
    };

    Edges sample() const {
        auto* r = top_->rootp;
        return Edges{
            top_->run != 0,
            r->top__DOT__pdp__DOT__b_mem_start != 0,
            r->top__DOT__pdp__DOT__tp1 != 0,
            r->top__DOT__pdp__DOT__tp2 != 0,
            r->top__DOT__pdp__DOT__tp3 != 0,
            r->top__DOT__pdp__DOT__tp4 != 0,
            r->top__DOT__pdp__DOT__ts1 != 0,
            r->top__DOT__pdp__DOT__ts2 != 0,
            r->top__DOT__pdp__DOT__ts3 != 0,
            r->top__DOT__pdp__DOT__ts4 != 0,
            r->top__DOT__pdp__DOT__iop1 != 0,
            r->top__DOT__pdp__DOT__iop2 != 0,
            r->top__DOT__pdp__DOT__iop4 != 0,
            r->top__DOT__pdp__DOT__io_on != 0,
            r->top__DOT__pdp__DOT__eae_run != 0,
            top_->state_fetch != 0,
            top_->state_defer != 0,
            top_->state_execute != 0,
        };
    }

    void trace(const Edges& a, const Edges& b) const {
        auto edge = [&](bool x, bool y, const char* name) {
            if (x != y)
                std::fprintf(stderr, "%10llu %s%s pc=%04o ma=%04o mb=%04o lac=%05o mq=%04o sc=%02o %c%c%c\n",
                             static_cast<unsigned long long>(now_), y ? "+" : "-", name,
                             top_->pc, top_->ma, top_->mb, top_->lac, top_->mq, top_->sc,
                             b.fetch ? 'F' : '.', b.defer ? 'D' : '.', b.execute ? 'E' : '.');
        };
        edge(a.run, b.run, "RUN");
        edge(a.mem_start, b.mem_start, "MEMSTART");
        edge(a.tp1, b.tp1, "TP1");
        edge(a.tp2, b.tp2, "TP2");
        edge(a.tp3, b.tp3, "TP3");
        edge(a.tp4, b.tp4, "TP4");
        edge(a.ts1, b.ts1, "TS1");
        edge(a.ts2, b.ts2, "TS2");
        edge(a.ts3, b.ts3, "TS3");
        edge(a.ts4, b.ts4, "TS4");
        edge(a.iop1, b.iop1, "IOP1");
        edge(a.iop2, b.iop2, "IOP2");
        edge(a.iop4, b.iop4, "IOP4");
        edge(a.io_on, b.io_on, "IOON");
        edge(a.eae_run, b.eae_run, "EAERUN");
    }

    void report(const Case& c, bool halted, uint64_t span, uint64_t cycles, uint64_t tp4s,
                uint64_t slow_iots,
                uint64_t key_to_fetch, const uint16_t* ram) const {
        std::ostringstream o;
        char buf[64];
        auto oct = [&](unsigned v) {
            std::snprintf(buf, sizeof buf, "\"%04o\"", v);
            return std::string(buf);
        };
        o << "{\"id\":\"" << c.id << "\",\"halted\":" << (halted ? "true" : "false")
          << ",\"pc\":" << oct(top_->pc) << ",\"l\":" << ((top_->lac >> 12) & 1)
          << ",\"ac\":" << oct(top_->lac & 07777) << ",\"mq\":" << oct(top_->mq)
          << ",\"sc\":" << oct(top_->sc) << ",\"ion\":" << (top_->ion ? 1 : 0)
          << ",\"ma\":" << oct(top_->ma) << ",\"mb\":" << oct(top_->mb)
          << ",\"lamps\":\"" << instruction_lamp() << state_lamps() << "\""
          << ",\"ticks\":" << span << ",\"cycles\":" << cycles << ",\"tp4\":" << tp4s << ",\"slow_iots\":" << slow_iots
          << ",\"key_to_fetch\":" << key_to_fetch
          << ",\"changed\":[";
        bool first = true;
        for (int a = 0; a < kFieldWords; a++) {
            if ((ram[a] & 07777) != c.image[a]) {
                o << (first ? "" : ",") << "[" << oct(a) << "," << oct(ram[a] & 07777) << "]";
                first = false;
            }
        }
        o << "]";
        if (c.mark >= 0) {
            o << ",\"mark\":";
            if (mark_seen_)
                o << "{\"ticks\":" << mark_.ticks << ",\"cycles\":" << mark_.cycles
                  << ",\"slow_iots\":" << mark_.slow_iots << "}";
            else
                o << "null";
        }
        o << ",\"output\":[";
        for (size_t i = 0; i < output_.size(); i++)
            o << (i ? "," : "") << "[" << output_[i].first << "," << output_[i].second << "]";
        o << "]}";
        std::cout << o.str() << std::endl;
    }

    // The instruction register's lamp that is lit (AND … OPR), or '-' when none is.
    std::string instruction_lamp() const {
        if (top_->inst_and) return "AND";
        if (top_->inst_tad) return "TAD";
        if (top_->inst_isz) return "ISZ";
        if (top_->inst_dca) return "DCA";
        if (top_->inst_jms) return "JMS";
        if (top_->inst_jmp) return "JMP";
        if (top_->inst_iot) return "IOT";
        if (top_->inst_opr) return "OPR";
        return "-";
    }
    // The major-state lamps lit: F(etch), D(efer), E(xecute), W(ord count), C(urrent address),
    // B(reak), after a space.
    std::string state_lamps() const {
        std::string s = " ";
        if (top_->state_fetch) s += 'F';
        if (top_->state_defer) s += 'D';
        if (top_->state_execute) s += 'E';
        if (top_->state_word_count) s += 'W';
        if (top_->state_cur_addr) s += 'C';
        if (top_->state_break) s += 'B';
        return s;
    }

    void release_keys() {
        top_->start = 0;
        top_->stop = 0;
        top_->cont = 0;
        top_->dep = 0;
        top_->exam = 0;
        top_->load_addr = 0;
        top_->sing_inst = 0;
        top_->sing_step = 0;
        top_->step = 0;
    }

    // One model clock period (10 ns): a rising and a falling edge.
    void tick() {
        for (int edge = 0; edge < 2; edge++) {
            top_->clk = !top_->clk;
            top_->eval();
            sim_time += 5;
        }
        now_++;
    }
    void ticks(int n) {
        for (int i = 0; i < n; i++) tick();
    }

    Vtop* top_;
    uint64_t now_ = 0;
    // The span from the mark address's first fetch to the HLT's (see `M`).
    struct Mark {
        uint64_t ticks = 0, cycles = 0, slow_iots = 0;
    };
    Mark mark_;
    bool mark_seen_ = false;
    // Characters the console printer sent: (ticks since the first memory cycle, code).
    std::vector<std::pair<uint64_t, unsigned>> output_;
};

unsigned parse_octal(const std::string& s, int line) {
    char* end = nullptr;
    unsigned long v = std::strtoul(s.c_str(), &end, 8);
    if (s.empty() || *end != '\0') {
        std::fprintf(stderr, "gate-driver: line %d: bad octal number '%s'\n", line, s.c_str());
        std::exit(2);
    }
    return static_cast<unsigned>(v);
}

}  // namespace

int main(int argc, char** argv) {
    Verilated::commandArgs(argc, argv);
    // Deterministic power-on state: every flip-flop the model does not initialise starts at 0.
    Verilated::randReset(0);
    Driver driver;
    Case c;
    bool open = false;
    std::string text;
    int line = 0;
    while (std::getline(std::cin, text)) {
        line++;
        std::istringstream in(text);
        std::string cmd;
        if (!(in >> cmd) || cmd[0] == '#') continue;
        if (cmd == "P") {
            std::string id, start, sr;
            unsigned long long limit = 0;
            if (!(in >> id >> start >> sr >> limit)) {
                std::fprintf(stderr, "gate-driver: line %d: P needs id start sr limit\n", line);
                return 2;
            }
            c = Case{};
            c.id = id;
            c.start = parse_octal(start, line);
            c.sr = parse_octal(sr, line);
            c.limit = limit;
            unsigned conts = 0;
            if (in >> conts) c.conts = conts;
            open = true;
        } else if (cmd == "W" && open) {
            std::string a, w;
            if (!(in >> a)) {
                std::fprintf(stderr, "gate-driver: line %d: W needs an address\n", line);
                return 2;
            }
            unsigned addr = parse_octal(a, line);
            while (in >> w) {
                if (addr >= kFieldWords) {
                    std::fprintf(stderr, "gate-driver: line %d: address beyond 7777\n", line);
                    return 2;
                }
                c.image[addr++] = parse_octal(w, line) & 07777;
            }
        } else if (cmd == "M" && open) {
            std::string a;
            if (!(in >> a)) {
                std::fprintf(stderr, "gate-driver: line %d: M needs an address\n", line);
                return 2;
            }
            c.mark = static_cast<int>(parse_octal(a, line) & 07777);
        } else if (cmd == "S" && open) {
            unsigned long long at = 0;
            if (!(in >> at) || at == 0) {
                std::fprintf(stderr, "gate-driver: line %d: S needs a tick count above 0\n", line);
                return 2;
            }
            c.stop_at = at;
        } else if (cmd == "T" && open) {
            c.trace = true;
        } else if (cmd == "G" && open) {
            driver.run(c);
            open = false;
        } else {
            std::fprintf(stderr, "gate-driver: line %d: unexpected '%s'\n", line, cmd.c_str());
            return 2;
        }
    }
    return 0;
}
