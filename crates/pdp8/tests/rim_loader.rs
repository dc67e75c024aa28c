//! The RIM loader words run against RIM tapes on a tiny test-only interpreter that knows just
//! the instructions the loader uses (the real CPU lives elsewhere). This checks the loader and
//! the RIM writer against each other, and against DEC's BIN-loader tape when `MAINDEC_DIR` is
//! set.

#[path = "shared/maindec_dir.rs"]
mod maindec_dir;
use maindec_dir::maindec_dir;

use pdp8::loaders::{RIM_LOADER_START, Reader, rim_loader};
use pdp8::tape::{Image, PunchOptions, Record, rim};

/// Just enough PDP-8 to run the RIM loader: DCA and JMP (direct or indirect, page zero or
/// current page), CLL/RTL, SPA/SNL, and the keyboard and reader IOTs with a reader that
/// always has the next frame ready when asked.
struct Mini {
    mem: Vec<u16>,
    pc: u16,
    ac: u16,
    link: bool,
    tape: Vec<u8>,
    next: usize,
    buffer: u8,
    flag: bool,
    /// The reader has been told to advance (KCC / RFC) and will have a frame at the next skip.
    advance: bool,
}

impl Mini {
    fn new(tape: Vec<u8>, reader: Reader) -> Mini {
        let mut mem = vec![0; 4096];
        for (a, w) in rim_loader(reader) {
            mem[usize::from(a)] = w;
        }
        Mini {
            mem,
            pc: RIM_LOADER_START,
            ac: 0,
            link: false,
            tape,
            next: 0,
            buffer: 0,
            flag: false,
            advance: false,
        }
    }

    /// Skip-on-flag: deliver the requested frame first. Returns None when the tape is used up.
    fn skip_flag(&mut self) -> Option<bool> {
        if self.advance {
            self.advance = false;
            let &c = self.tape.get(self.next)?;
            self.next += 1;
            self.buffer = c;
            self.flag = true;
        }
        if !self.flag && self.next >= self.tape.len() {
            return None;
        }
        Some(self.flag)
    }

    /// Run until the loader waits for a frame the tape no longer has.
    fn run(&mut self) {
        for _ in 0..10_000_000 {
            let ir = self.mem[usize::from(self.pc)];
            let here = self.pc;
            self.pc = (self.pc + 1) & 0o7777;
            match ir >> 9 {
                3 | 5 => {
                    let mut ea = ir & 0o177;
                    if ir & 0o200 != 0 {
                        ea |= here & 0o7600;
                    }
                    if ir & 0o400 != 0 {
                        ea = self.mem[usize::from(ea)];
                    }
                    if ir >> 9 == 3 {
                        self.mem[usize::from(ea)] = self.ac;
                        self.ac = 0;
                    } else {
                        self.pc = ea;
                    }
                }
                6 => {
                    let skip = match ir {
                        0o6031 | 0o6011 => match self.skip_flag() {
                            Some(s) => s,
                            None => return,
                        },
                        0o6032 => {
                            self.ac = 0;
                            self.flag = false;
                            self.advance = true;
                            false
                        }
                        0o6036 => {
                            self.ac = u16::from(self.buffer);
                            self.flag = false;
                            self.advance = true;
                            false
                        }
                        0o6034 => {
                            self.ac |= u16::from(self.buffer);
                            false
                        }
                        0o6014 => {
                            self.flag = false;
                            self.advance = true;
                            false
                        }
                        0o6016 => {
                            self.ac |= u16::from(self.buffer);
                            self.flag = false;
                            self.advance = true;
                            false
                        }
                        _ => panic!("IOT {ir:04o} at {here:04o} not in the loader"),
                    };
                    if skip {
                        self.pc = (self.pc + 1) & 0o7777;
                    }
                }
                7 => match ir {
                    0o7106 | 0o7006 => {
                        if ir & 0o100 != 0 {
                            self.link = false;
                        }
                        for _ in 0..2 {
                            let l = u16::from(self.link);
                            self.link = self.ac & 0o4000 != 0;
                            self.ac = ((self.ac << 1) | l) & 0o7777;
                        }
                    }
                    0o7510 | 0o7420 => {
                        let skip = if ir == 0o7510 {
                            self.ac & 0o4000 == 0
                        } else {
                            self.link
                        };
                        if skip {
                            self.pc = (self.pc + 1) & 0o7777;
                        }
                    }
                    _ => panic!("operate {ir:04o} at {here:04o} not in the loader"),
                },
                _ => panic!("instruction {ir:04o} at {here:04o} not in the loader"),
            }
        }
        panic!("loader did not finish");
    }

    /// Memory outside the loader (7756–7776) that is not zero.
    fn loaded(&self) -> Image {
        let mut image = Image::new();
        for (a, &w) in self.mem.iter().enumerate() {
            let a = a as u16;
            if w != 0 && !(0o7756..=0o7776).contains(&a) {
                image.set(0, a, w);
            }
        }
        image
    }
}

fn nonzero(image: &Image) -> Image {
    image.iter().filter(|&(_, w)| w != 0).collect()
}

#[test]
fn both_loaders_load_a_punched_rim_tape() {
    let records = [
        Record::Origin(0o200),
        Record::Data(0o7300),
        Record::Data(0o1234),
        Record::Data(0o0000),
        Record::Data(0o7777),
        Record::Origin(0o7777),
        Record::Data(0o5301),
        Record::Data(0o4321), // wraps to 0000
        Record::Origin(0o7600),
        Record::Data(0o0001),
    ];
    let tape = rim::encode(&records, &PunchOptions::default()).unwrap();
    let expected = nonzero(&Image::from_records(&records));
    for reader in [Reader::LowSpeed, Reader::HighSpeed] {
        let mut m = Mini::new(tape.clone(), reader);
        m.run();
        assert_eq!(m.loaded(), expected, "{reader:?}");
        assert_eq!(m.mem[0o7777], 0o5301);
        assert_eq!(m.mem[0], 0o4321);
    }
}

#[test]
#[cfg_attr(not(maindec), ignore = "DEC tapes not found: set MAINDEC_DIR")]
fn both_loaders_load_decs_bin_loader_tape_as_the_decoder_does() {
    let dir = maindec_dir();
    let bytes = std::fs::read(dir.join("dec-08-lbaa-pm")).unwrap();
    let decoded = rim::decode(&bytes).unwrap().image();
    for reader in [Reader::LowSpeed, Reader::HighSpeed] {
        let mut m = Mini::new(bytes.clone(), reader);
        m.run();
        assert_eq!(m.mem[0o7777], 0o5301, "{reader:?}");
        // The loader tape does not touch 7756-7775 (where the RIM loader runs), so compare
        // everything outside the RIM loader that either side sets to non-zero.
        let outside = |i: &Image| -> Image {
            i.iter()
                .filter(|(l, w)| *w != 0 && !(0o7756..=0o7776).contains(&l.address))
                .collect()
        };
        assert_eq!(outside(&m.loaded()), outside(&decoded), "{reader:?}");
    }
}
