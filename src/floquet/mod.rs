pub struct Receptance;
