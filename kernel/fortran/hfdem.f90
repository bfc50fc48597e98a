!> hfdem: Fortran binding of the hfdem C ABI (kernel/include/hfdem.h).
!>
!> The cohesive law of Eqs. (1)-(6) of Zhou et al., Modelling 4(1) 2023.
!> Units: mm, N, s, MPa, N/mm, N/mm^3. Every type below is interoperable
!> (bind(c)) with the struct of the same name in hfdem.h; every interface
!> calls the C symbol directly, so there is no Fortran code between the
!> host and the Rust kernel except the two string helpers.
!>
!> Properties (props(1:8)): K1, K2 (N/mm^3), sigma_0, tau_0 (MPa), G1c,
!> G_shear_c (N/mm), exponent (gamma >= 1 of the Eq. 5 power law, or eta > 0 of
!> Benzeggagh-Kenane), law options (0 linear softening and power law, 1 printed
!> Eq. 2 and power law, 2 linear and Benzeggagh-Kenane, 3 printed Eq. 2 and BK).
!> State per point (3): delta_max (mm), D, dissipated energy (N/mm).
!> (Fortran names are case-insensitive, so the counts are HFDEM_N_PROPS,
!> HFDEM_N_STATEV, HFDEM_N_COMP here and the functions keep the C names.)
!> Statuses: HFDEM_FAILED = -1, HFDEM_UNRELIABLE = 0, HFDEM_OK = 1.
module hfdem
  use, intrinsic :: iso_c_binding
  implicit none
  private

  integer(c_int32_t), parameter, public :: HFDEM_FAILED = -1
  integer(c_int32_t), parameter, public :: HFDEM_UNRELIABLE = 0
  integer(c_int32_t), parameter, public :: HFDEM_OK = 1
  integer(c_int32_t), parameter, public :: HFDEM_N_PROPS = 8
  integer(c_int32_t), parameter, public :: HFDEM_N_STATEV = 3
  integer(c_int32_t), parameter, public :: HFDEM_N_COMP = 3
  integer(c_int32_t), parameter, public :: HFDEM_N_WEIBULL = 4

  !> A validated law in double precision (plain data, nothing to free).
  type, bind(c), public :: hfdem_law_f64
    real(c_double) :: props(8) = 0.0_c_double
    integer(c_int32_t) :: tag = 0
    integer(c_int32_t) :: reserved = 0
  end type

  !> A validated law in single precision.
  type, bind(c), public :: hfdem_law_f32
    real(c_float) :: props(8) = 0.0_c_float
    integer(c_int32_t) :: tag = 0
    integer(c_int32_t) :: reserved = 0
  end type

  !> A strided array: component c of point p (0-based) is
  !> data[p * point_stride + c * comp_stride], strides in elements. For a
  !> Fortran array a(nblock, ncomp): point_stride = 1, comp_stride = nblock;
  !> for a(ncomp, nblock): point_stride = ncomp, comp_stride = 1.
  type, bind(c), public :: hfdem_array
    type(c_ptr) :: data = c_null_ptr
    integer(c_size_t) :: point_stride = 0
    integer(c_size_t) :: comp_stride = 0
  end type

  !> A strided int32_t array, one value per point.
  type, bind(c), public :: hfdem_flags
    type(c_ptr) :: data = c_null_ptr
    integer(c_size_t) :: point_stride = 0
  end type

  !> HfdemBlockF64 and HfdemBlockF32 (same layout: the precision is that
  !> of the arrays pointed to). Optional outputs stay c_null_ptr.
  type, bind(c), public :: hfdem_block
    integer(c_size_t) :: nblock = 0
    type(hfdem_array) :: strength
    type(hfdem_array) :: opening
    type(hfdem_array) :: state_old
    type(hfdem_array) :: state_new
    type(hfdem_array) :: traction
    type(hfdem_flags) :: failed
    type(hfdem_array) :: dissipated
    type(hfdem_array) :: dt_factor
  end type

  !> HfdemReport.
  type, bind(c), public :: hfdem_report
    integer(c_size_t) :: n_ok = 0
    integer(c_size_t) :: n_non_finite = 0
    integer(c_size_t) :: n_invalid_strength = 0
    integer(c_size_t) :: n_failed = 0
    integer(c_int64_t) :: first_rejected = -1
    integer(c_int32_t) :: error = 0
  end type

  integer(c_int32_t), parameter, public :: HFDEM_RULE_NODAL = 0
  integer(c_int32_t), parameter, public :: HFDEM_RULE_GAUSS = 1

  !> HfdemFacetInF64: one six-node facet's inputs (node pairs 0-2
  !> counter-clockwise seen from side B; reference(3*k+1:3*k+3) is pair
  !> k's position, displacement the nodes a0, a1, a2, b0, b1, b2,
  !> state(3*p+1:3*p+3) point p's delta_max, D, G).
  type, bind(c), public :: hfdem_facet_in_f64
    real(c_double) :: reference(9) = 0.0_c_double
    real(c_double) :: displacement(18) = 0.0_c_double
    real(c_double) :: state(9) = 0.0_c_double
    real(c_double) :: strength = 0.0_c_double
    real(c_double) :: scale = 1.0_c_double
  end type

  !> HfdemFacetOutF64: node forces (N), point tractions (MPa, local),
  !> new states, the frame (rows n, t1, t2), energies (N mm), the pair
  !> stiffness of the stable step (N/mm), the reference area (mm^2).
  type, bind(c), public :: hfdem_facet_out_f64
    real(c_double) :: force(18) = 0.0_c_double
    real(c_double) :: traction(9) = 0.0_c_double
    real(c_double) :: state(9) = 0.0_c_double
    real(c_double) :: frame(9) = 0.0_c_double
    real(c_double) :: dissipated = 0.0_c_double
    real(c_double) :: recoverable = 0.0_c_double
    real(c_double) :: pair_stiffness = 0.0_c_double
    real(c_double) :: area = 0.0_c_double
    integer(c_int32_t) :: n_rejected = 0
    integer(c_int32_t) :: reserved = 0
  end type

  public :: hfdem_nstatev, hfdem_nprops, hfdem_law_init_f64, hfdem_law_init_f32
  public :: hfdem_integrate_f64, hfdem_integrate_f32, hfdem_strength_limit_f64
  public :: hfdem_stable_step_f64, hfdem_stable_step_f32, hfdem_facet_strengths, hfdem_facet_f64
  public :: hfdem_version, hfdem_message, hfdem_error_text

  interface
    function hfdem_nstatev() bind(c, name='hfdem_nstatev') result(n)
      import :: c_int32_t
      integer(c_int32_t) :: n
    end function

    function hfdem_nprops() bind(c, name='hfdem_nprops') result(n)
      import :: c_int32_t
      integer(c_int32_t) :: n
    end function

    function hfdem_version_c() bind(c, name='hfdem_version') result(p)
      import :: c_ptr
      type(c_ptr) :: p
    end function

    function hfdem_error_message_c(error) bind(c, name='hfdem_error_message') result(p)
      import :: c_ptr, c_int32_t
      integer(c_int32_t), value :: error
      type(c_ptr) :: p
    end function

    !> Validates props(1:nprops) (nprops must be 8) and fills law; on
    !> failure returns HFDEM_FAILED with a NUL-terminated message in msg.
    function hfdem_law_init_f64(law, props, nprops, msg, msg_len) bind(c, name='hfdem_law_init_f64') &
        result(status)
      import :: hfdem_law_f64, c_double, c_int32_t, c_char, c_size_t
      type(hfdem_law_f64), intent(inout) :: law
      real(c_double), intent(in) :: props(*)
      integer(c_int32_t), value :: nprops
      character(kind=c_char), intent(inout) :: msg(*)
      integer(c_size_t), value :: msg_len
      integer(c_int32_t) :: status
    end function

    function hfdem_law_init_f32(law, props, nprops, msg, msg_len) bind(c, name='hfdem_law_init_f32') &
        result(status)
      import :: hfdem_law_f32, c_float, c_int32_t, c_char, c_size_t
      type(hfdem_law_f32), intent(inout) :: law
      real(c_float), intent(in) :: props(*)
      integer(c_int32_t), value :: nprops
      character(kind=c_char), intent(inout) :: msg(*)
      integer(c_size_t), value :: msg_len
      integer(c_int32_t) :: status
    end function

    function hfdem_strength_limit_f64(law) bind(c, name='hfdem_strength_limit_f64') result(s)
      import :: hfdem_law_f64, c_double
      type(hfdem_law_f64), intent(in) :: law
      real(c_double) :: s
    end function

    !> Critical step (s) of a point of damage d between lumped areal
    !> masses m1, m2 (t/mm^2): 2 sqrt(m1 m2 / ((m1 + m2) k)), k = max(K1,
    !> (1 - d) K2); NaN for an invalid law, mass or damage.
    function hfdem_stable_step_f64(law, damage, m1, m2) bind(c, name='hfdem_stable_step_f64') result(dt)
      import :: hfdem_law_f64, c_double
      type(hfdem_law_f64), intent(in) :: law
      real(c_double), value :: damage, m1, m2
      real(c_double) :: dt
    end function

    function hfdem_stable_step_f32(law, damage, m1, m2) bind(c, name='hfdem_stable_step_f32') result(dt)
      import :: hfdem_law_f32, c_float
      type(hfdem_law_f32), intent(in) :: law
      real(c_float), value :: damage, m1, m2
      real(c_float) :: dt
    end function

    !> Eq. (8) strengths (MPa) of the n facets numbered first, first + 1,
    !> ... (hfdem numbers its cohesive elements from 0) with areas area(1:n)
    !> (mm^2), params = (m0, sigma_0, A0, m_a), nparams = HFDEM_N_WEIBULL:
    !> what hfdem run assigns for scene seed `seed`. On failure returns
    !> HFDEM_FAILED, strength untouched, the message naming the field.
    function hfdem_facet_strengths(params, nparams, seed, first, area, n, strength, msg, msg_len) &
        bind(c, name='hfdem_facet_strengths') result(status)
      import :: c_double, c_int32_t, c_int64_t, c_size_t, c_char
      real(c_double), intent(in) :: params(*)
      integer(c_int32_t), value :: nparams
      integer(c_int64_t), value :: seed, first
      real(c_double), intent(in) :: area(*)
      integer(c_size_t), value :: n
      real(c_double), intent(inout) :: strength(*)
      character(kind=c_char), intent(inout) :: msg(*)
      integer(c_size_t), value :: msg_len
      integer(c_int32_t) :: status
    end function

    !> Eqs. (1)-(6) on one six-node facet (rule HFDEM_RULE_NODAL or
    !> HFDEM_RULE_GAUSS); HFDEM_FAILED leaves out untouched.
    function hfdem_facet_f64(law, rule, input, out) bind(c, name='hfdem_facet_f64') result(status)
      import :: hfdem_law_f64, hfdem_facet_in_f64, hfdem_facet_out_f64, c_int32_t
      type(hfdem_law_f64), intent(in) :: law
      integer(c_int32_t), value :: rule
      type(hfdem_facet_in_f64), intent(in) :: input
      type(hfdem_facet_out_f64), intent(inout) :: out
      integer(c_int32_t) :: status
    end function

    !> Eqs. (1)-(6) over a block of double-precision points.
    function hfdem_integrate_f64(law, block, report) bind(c, name='hfdem_integrate_f64') result(status)
      import :: hfdem_law_f64, hfdem_block, hfdem_report, c_int32_t
      type(hfdem_law_f64), intent(in) :: law
      type(hfdem_block), intent(in) :: block
      type(hfdem_report), intent(inout) :: report
      integer(c_int32_t) :: status
    end function

    !> Eqs. (1)-(6) over a block of single-precision points.
    function hfdem_integrate_f32(law, block, report) bind(c, name='hfdem_integrate_f32') result(status)
      import :: hfdem_law_f32, hfdem_block, hfdem_report, c_int32_t
      type(hfdem_law_f32), intent(in) :: law
      type(hfdem_block), intent(in) :: block
      type(hfdem_report), intent(inout) :: report
      integer(c_int32_t) :: status
    end function
  end interface

contains

  !> Copies a NUL-terminated C string into a Fortran string.
  function c_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: n, i
    if (.not. c_associated(p)) then
      s = ''
      return
    end if
    call c_f_pointer(p, chars, [4096])
    n = 0
    do while (n < 4096)
      if (chars(n + 1) == c_null_char) exit
      n = n + 1
    end do
    allocate (character(len=n) :: s)
    do i = 1, n
      s(i:i) = chars(i)
    end do
  end function

  !> The library version, e.g. '0.1.0'.
  function hfdem_version() result(s)
    character(len=:), allocatable :: s
    s = c_string(hfdem_version_c())
  end function

  !> Description of an HFDEM_ERROR_* code (report%error).
  function hfdem_error_text(error) result(s)
    integer(c_int32_t), intent(in) :: error
    character(len=:), allocatable :: s
    s = c_string(hfdem_error_message_c(error))
  end function

  !> The message written by hfdem_law_init_* into msg, as a Fortran string.
  function hfdem_message(msg) result(s)
    character(kind=c_char), intent(in) :: msg(:)
    character(len=:), allocatable :: s
    integer :: n, i
    n = 0
    do while (n < size(msg))
      if (msg(n + 1) == c_null_char) exit
      n = n + 1
    end do
    allocate (character(len=n) :: s)
    do i = 1, n
      s(i:i) = msg(i)
    end do
  end function

end module hfdem
