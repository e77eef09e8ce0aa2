//! `closed_names!` (src/names.rs): the list, the name, the parse and its error, Display, FromStr
//! and serde of a closed set, from one spelling per variant.
use stokesbed::Error;

stokesbed::closed_names! {
    /// How a bed starts.
    #[derive(Default)]
    pub enum Start("bed") {
        /// At random.
        Random = "random",
        #[default]
        Packed = "packed",
        AtContact = "at-contact",
    }
}

#[test]
fn a_closed_set_is_spelled_once_and_read_everywhere() {
    assert_eq!(Start::ALL, [Start::Random, Start::Packed, Start::AtContact]);
    assert_eq!(Start::NAMES, ["random", "packed", "at-contact"]);
    assert_eq!(Start::ALL.map(Start::name), Start::NAMES);
    assert_eq!(Start::default(), Start::Packed);
    for s in Start::ALL {
        assert_eq!(Start::parse(s.name()), Ok(s));
        assert_eq!(s.to_string().parse::<Start>(), Ok(s));
        assert_eq!(serde_json::to_string(&s).unwrap(), format!("\"{}\"", s.name()));
        assert_eq!(serde_json::from_str::<Start>(&format!("\"{}\"", s.name())).unwrap(), s);
    }
    assert!(Start::Random < Start::AtContact, "ordered as declared");
}

#[test]
fn an_unknown_name_is_refused_with_the_names() {
    let e = Start::parse("lumpy").unwrap_err();
    assert_eq!(e.to_string(), "bed must be one of random, packed, at-contact; got \"lumpy\"");
    assert!(Start::parse("Random").is_err(), "names are case-sensitive");
    assert_eq!(Error::from(e), Error::invalid("bed", "must be one of random, packed, at-contact; got \"lumpy\""));
    let serde = serde_json::from_str::<Start>("\"lumpy\"").unwrap_err().to_string();
    assert!(serde.starts_with("unknown variant `lumpy`, expected one of `random`, `packed`, `at-contact`"), "{serde}");
    assert!(serde_json::from_str::<Start>("1").is_err(), "not a string");
    // As a map key (the page's slider values are keyed by `Control`).
    let map: std::collections::BTreeMap<Start, u8> = serde_json::from_str(r#"{"packed": 1}"#).unwrap();
    assert_eq!(map[&Start::Packed], 1);
}
