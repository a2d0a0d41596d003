//! The causes of a refused URDF (or of the robot-file keys that point into it), one variant
//! each, with the element and line they concern.

/// What is wrong with a URDF or the robot-file keys that point into it
/// ([`ModelError::Urdf`](super::ModelError::Urdf)).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfReason {
    /// The robot file points at a `.xacro` file.
    #[error(
        "xacro files are not read directly; expand it first, e.g. \
         `xacro robot.urdf.xacro > robot.urdf`, and point `urdf` at the result"
    )]
    XacroPath,
    /// The file contains unexpanded xacro elements or substitutions (in a tag: comments and
    /// CDATA are not read).
    #[error(
        "line {line}: {found}: this is a xacro file, not plain URDF; expand it first, e.g. \
         `xacro robot.urdf.xacro > robot.urdf`"
    )]
    XacroContent {
        /// The 1-based line of the tag.
        line: usize,
        /// What was found: the xacro element, or the substitution and the element it is in.
        found: String,
    },
    /// The XML parser rejected the file.
    #[error("not well-formed XML: {message}")]
    NotWellFormedXml {
        /// The XML parser's message.
        message: String,
    },
    /// urdf-rs rejected the file.
    #[error("malformed URDF: {message}")]
    Malformed {
        /// urdf-rs's message.
        message: String,
    },
    /// The root element is not `<robot>`.
    #[error("the root element must be <robot>")]
    RootNotRobot,
    /// Elements are nested deeper than [`crate::urdf::MAX_DEPTH`] (a URDF needs 4 levels).
    #[error("elements nested deeper than {max} levels (at line {line}); a URDF needs 4")]
    TooDeep {
        /// The limit.
        max: usize,
        /// The line where the limit is passed.
        line: usize,
    },
    /// More links or joints than [`crate::urdf::MAX_ELEMENTS`].
    #[error("{count} <{tag}> elements exceed the limit of {max}")]
    TooMany {
        /// `link` or `joint`.
        tag: &'static str,
        /// How many the file has.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// An element that may appear once appears more often.
    #[error("more than one <{tag}> element")]
    MoreThanOne {
        /// The repeated child element.
        tag: String,
    },
    /// A required child element is missing.
    #[error("missing <{tag}>")]
    MissingElement {
        /// The missing child element.
        tag: &'static str,
    },
    /// A required attribute is missing.
    #[error("<{tag}> lacks the required attribute `{attr}`")]
    MissingAttribute {
        /// The element.
        tag: String,
        /// The attribute.
        attr: String,
    },
    /// An attribute that is not a (finite) number.
    #[error("attribute `{attr}` = \"{value}\" is not a {}number", if *finite { "finite " } else { "" })]
    NotANumber {
        /// The attribute.
        attr: String,
        /// Its text.
        value: String,
        /// Whether infinities are also rejected.
        finite: bool,
    },
    /// A vector attribute without exactly three entries.
    #[error("attribute `{attr}` = \"{value}\" must hold 3 numbers, found {found}")]
    NotThreeNumbers {
        /// The attribute.
        attr: String,
        /// Its text.
        value: String,
        /// Entries found.
        found: usize,
    },
    /// Two links with the same name.
    #[error("duplicate link name")]
    DuplicateLink,
    /// Two joints with the same name.
    #[error("duplicate joint name")]
    DuplicateJoint,
    /// A joint type URDF does not define.
    #[error(
        "unknown joint type `{found}`; expected one of {:?}",
        crate::urdf::JOINT_TYPES
    )]
    UnknownJointType {
        /// The value in the file.
        found: String,
    },
    /// A joint axis of zero length.
    #[error("the axis is the zero vector")]
    ZeroAxis,
    /// A joint naming a link that does not exist.
    #[error("{role} link `{link}` is not defined (dangling joint)")]
    DanglingJoint {
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A joint whose parent and child are the same link.
    #[error("parent and child are the same link (cycle)")]
    SelfLoop,
    /// A link that is the child of two joints.
    #[error("has two parents, through joints `{first}` and `{second}` (the URDF must be a tree)")]
    TwoParents {
        /// The first parent joint.
        first: String,
        /// The second parent joint.
        second: String,
    },
    /// A link on a cycle of joints.
    #[error("lies on a cycle of joints (the URDF must be a tree)")]
    Cycle,
    /// `base_link` or `tip_link` names no link of the URDF.
    #[error("the URDF {urdf} has no link named `{link}`")]
    NoSuchLink {
        /// The URDF file.
        urdf: String,
        /// The missing link.
        link: String,
    },
    /// `tip_link` does not lie below `base_link`.
    #[error(
        "is not reachable from base_link `{base}` in {urdf} (walking up from the tip ends at the \
         root link `{root}`)"
    )]
    UnreachableTip {
        /// The base link.
        base: String,
        /// The URDF file.
        urdf: String,
        /// Where walking up from the tip ends.
        root: String,
    },
    /// A joint on the chain of a type symdyn cannot use.
    #[error(
        "{kind} joints cannot be part of the chain; only revolute, continuous, prismatic and \
         fixed joints can"
    )]
    UnsupportedChainJoint {
        /// The URDF joint type.
        kind: &'static str,
    },
    /// A chain joint whose `<mimic>` names a joint the URDF does not have.
    #[error("mimics joint `{target}`, which the URDF {urdf} does not have")]
    MimicOfMissing {
        /// The URDF file.
        urdf: String,
        /// The mimicked joint.
        target: String,
    },
    /// A chain joint that mimics a joint which is not a moving joint of the chain (a joint
    /// off the chain, or a fixed one): its coordinate would not be one of the robot's.
    #[error(
        "mimics joint `{target}`, which is not a moving joint of the chain {chain}; a \
         mimic joint in the chain must follow a revolute, continuous or prismatic joint of the \
         same chain"
    )]
    MimicOffChain {
        /// The mimicked joint.
        target: String,
        /// The chain, `base_link -> tip_link`.
        chain: String,
    },
    /// A chain joint that mimics a mimic joint (itself included: a cycle).
    #[error(
        "mimics joint `{target}`, which is itself a mimic joint (of `{its_target}`); a mimic \
         joint must follow an independent joint (mimic the joint it mimics instead)"
    )]
    MimicOfMimic {
        /// The mimicked joint.
        target: String,
        /// The joint that one mimics.
        its_target: String,
    },
    /// A `<mimic multiplier="0">`: the joint would not move with its coordinate at all.
    #[error(
        "multiplier 0 holds the joint at its offset; write it as a fixed joint (or a locked one) \
         instead"
    )]
    MimicZeroMultiplier,
    /// A `locked` or `drives` key naming no joint of the URDF.
    #[error("the URDF {urdf} has no joint named `{joint}`")]
    NoSuchJoint {
        /// The URDF file.
        urdf: String,
        /// The missing joint.
        joint: String,
    },
    /// A `drives` key naming a joint off the chain.
    #[error("is not a joint of the chain; drive terms apply to chain joints only")]
    DriveOffChain,
    /// A `locked` key naming a joint of the chain.
    #[error("is a joint of the chain; only joints off the chain can be locked")]
    LockedOnChain,
    /// A `locked` position that is infinite or NaN.
    #[error("the locked position must be finite")]
    LockedNotFinite,
    /// A `locked` position outside the joint's `<limit>`.
    #[error("the locked position {position} is outside the joint's limits [{lower}, {upper}]")]
    LockedOutOfRange {
        /// The locked position.
        position: f64,
        /// The joint's lower limit.
        lower: f64,
        /// The joint's upper limit.
        upper: f64,
    },
    /// A `locked` position so far out that the lumped inertia of the body overflows.
    #[error(
        "locking at {position} moves link {link} so far that the lumped inertia of the body of \
         {body} is not finite"
    )]
    LockedOverflow {
        /// The locked position.
        position: f64,
        /// The link it moves.
        link: String,
        /// The chain joint whose body it is lumped into.
        body: String,
    },
}
