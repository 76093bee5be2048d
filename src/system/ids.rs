//! Typed indices into the assembled system's tables, so that a contact cannot index the
//! profiles (the DOF indices are in [`crate::dofs`]).

macro_rules! index_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(usize);

        impl $name {
            pub fn new(i: usize) -> $name {
                $name(i)
            }
            pub fn index(self) -> usize {
                self.0
            }
        }
    };
}

index_type!(
    /// A contact point riding on a guideway line.
    ContactId
);
index_type!(
    /// A roughness profile (`$.roughness[k]`).
    ProfileId
);
index_type!(
    /// A prescribed function (a `prescribed` constraint).
    FuncId
);
