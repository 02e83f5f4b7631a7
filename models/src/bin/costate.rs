fn main() {
    eprintln!("costate: no commands yet");
    std::process::exit(2);
}
