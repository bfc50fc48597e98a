!> VUMAT shim: the hfdem cohesive law (Eqs. 1-6) as an Abaqus/Explicit
!> user material for cohesive elements (COH3D6, COH3D8) with a
!> traction-separation response (ndir = 1, nshr = 2), calling the C ABI
!> through module hfdem. No `save` variables, no caches: the law is
!> rebuilt from props on every call (a few divisions and square roots per
!> block) and all history lives in the state variables.
!>
!> Material definition:
!>   *USER MATERIAL, CONSTANTS=9
!>   K1, K2, sigma_0, tau_0, G1c, G_shear_c, exponent, law options,
!>   T0
!>   *DEPVAR, DELETE=8
!>   8
!> with T0 the constitutive thickness (mm; <= 0 or absent means 1, the
!> Abaqus default for traction-separation), and per-facet strengths (Eq. 8)
!> given as state variable 7 through *INITIAL CONDITIONS, TYPE=SOLUTION
!> (0 means sigma_0). Set state variable 8 to 1 there as well.
!>
!> State variables (nstatev >= 8), per point:
!>   1-3  total separation: normal, shear 1, shear 2 (mm)
!>   4    delta_max, largest effective opening (mm)
!>   5    damage D (0..1)
!>   6    dissipated energy per unit area (N/mm)
!>   7    facet normal strength (MPa), input, copied through
!>   8    status: 1 active, 0 failed (D = 1): Abaqus deletes the element
!> Stresses: the traction (normal, shear 1, shear 2) in MPa. Energies per
!> unit mass, with mass = density * T0 per unit area.
!>
!> Abaqus/Explicit must run in double precision (abaqus double=both), or
!> the arrays must be copied to c_double (or this shim switched to
!> hfdem_integrate_f32 with real(c_float) arguments). For Abaqus, put
!> hfdem.f90 and this file in one user-subroutine file and link
!> libhfdem_capi.a.
subroutine vumat(nblock, ndir, nshr, nstatev, nfieldv, nprops, lanneal, &
                 stepTime, totalTime, dt, cmname, coordMp, charLength, &
                 props, density, strainInc, relSpinInc, &
                 tempOld, stretchOld, defgradOld, fieldOld, &
                 stressOld, stateOld, enerInternOld, enerInelasOld, &
                 tempNew, stretchNew, defgradNew, fieldNew, &
                 stressNew, stateNew, enerInternNew, enerInelasNew)
  use, intrinsic :: iso_c_binding
  use hfdem
  implicit none
  integer, intent(in) :: nblock, ndir, nshr, nstatev, nfieldv, nprops, lanneal
  real(c_double), intent(in) :: stepTime, totalTime, dt
  character(len=80), intent(in) :: cmname
  real(c_double), intent(in) :: coordMp(nblock, *), charLength(nblock), props(nprops), density(nblock)
  real(c_double), intent(in) :: strainInc(nblock, ndir + nshr), relSpinInc(nblock, *)
  real(c_double), intent(in) :: tempOld(nblock), stretchOld(nblock, *), defgradOld(nblock, *)
  real(c_double), intent(in) :: fieldOld(nblock, *)
  real(c_double), intent(in) :: stressOld(nblock, ndir + nshr)
  real(c_double), intent(in), target :: stateOld(nblock, nstatev)
  real(c_double), intent(in) :: enerInternOld(nblock), enerInelasOld(nblock)
  real(c_double), intent(in) :: tempNew(nblock), stretchNew(nblock, *), defgradNew(nblock, *)
  real(c_double), intent(in) :: fieldNew(nblock, *)
  ! Written by the C library through c_loc pointers stored in `block`: volatile,
  ! so that an optimising compiler does not keep values from before the call.
  real(c_double), intent(inout), target, volatile :: stressNew(nblock, ndir + nshr), stateNew(nblock, nstatev)
  real(c_double), intent(inout) :: enerInternNew(nblock), enerInelasNew(nblock)

  integer, parameter :: NSTATEV_SHIM = 8
  type(hfdem_law_f64) :: law
  type(hfdem_block) :: block
  type(hfdem_report) :: report
  character(kind=c_char) :: msg(256)
  real(c_double), target :: strength(nblock)
  integer(c_int32_t), target, volatile :: failed(nblock)
  real(c_double) :: t0, stiff(3), mass
  integer(c_int32_t) :: status
  integer :: k, c

  if (ndir /= 1 .or. nshr /= 2 .or. nstatev < NSTATEV_SHIM .or. nprops < HFDEM_N_PROPS) then
    write (*, '(a,a,4(a,i0))') 'vumat_hfdem: material ', trim(cmname), ': need ndir = 1 (got ', ndir, &
      '), nshr = 2 (', nshr, '), nstatev >= 8 (', nstatev, '), nprops >= 8 (', nprops
    error stop 1
  end if
  status = hfdem_law_init_f64(law, props, HFDEM_N_PROPS, msg, int(size(msg), c_size_t))
  if (status /= HFDEM_OK) then
    write (*, '(a,a,a,a)') 'vumat_hfdem: material ', trim(cmname), ': ', hfdem_message(msg)
    error stop 1
  end if
  t0 = 1.0_c_double
  if (nprops >= 9) then
    if (props(9) > 0.0_c_double) t0 = props(9)
  end if

  ! Packaging call (Abaqus probes the response with a fake increment
  ! before the first increment): purely elastic, state untouched.
  if (totalTime == 0.0_c_double .and. stepTime == 0.0_c_double) then
    stiff = [props(1), props(2), props(2)]
    do c = 1, 3
      stressNew(:, c) = stressOld(:, c) + stiff(c) * strainInc(:, c) * t0
    end do
    stateNew = stateOld
    return
  end if

  ! Total separation (mm): the kernel takes the opening at the end of the step.
  do c = 1, 3
    stateNew(:, c) = stateOld(:, c) + strainInc(:, c) * t0
  end do
  do k = 1, nblock
    strength(k) = stateOld(k, 7)
    if (.not. (strength(k) > 0.0_c_double)) strength(k) = props(3)
  end do

  ! Point-fastest Fortran arrays a(nblock, ncomp): point stride 1,
  ! component stride nblock.
  block%nblock = int(nblock, c_size_t)
  block%strength = hfdem_array(c_loc(strength), 1_c_size_t, 0_c_size_t)
  block%opening = hfdem_array(c_loc(stateNew(1, 1)), 1_c_size_t, int(nblock, c_size_t))
  block%state_old = hfdem_array(c_loc(stateOld(1, 4)), 1_c_size_t, int(nblock, c_size_t))
  block%state_new = hfdem_array(c_loc(stateNew(1, 4)), 1_c_size_t, int(nblock, c_size_t))
  block%traction = hfdem_array(c_loc(stressNew(1, 1)), 1_c_size_t, int(nblock, c_size_t))
  block%failed = hfdem_flags(c_loc(failed), 1_c_size_t)
  status = hfdem_integrate_f64(law, block, report)
  if (status == HFDEM_FAILED) then
    write (*, '(a,a,a,a)') 'vumat_hfdem: material ', trim(cmname), ': ', hfdem_error_text(report%error)
    error stop 1
  end if
  ! HFDEM_UNRELIABLE: the rejected points (non-finite separation, strength
  ! above the law's limit) keep their state and carry no traction.

  do k = 1, nblock
    stateNew(k, 7) = strength(k)
    stateNew(k, 8) = real(1 - failed(k), c_double)
    mass = density(k) * t0
    if (mass > 0.0_c_double) then
      enerInternNew(k) = enerInternOld(k) + 0.5_c_double * t0 * &
        sum((stressOld(k, :) + stressNew(k, :)) * strainInc(k, :)) / mass
      enerInelasNew(k) = stateNew(k, 6) / mass
    else
      enerInternNew(k) = enerInternOld(k)
      enerInelasNew(k) = enerInelasOld(k)
    end if
  end do
  do c = 9, nstatev
    stateNew(:, c) = stateOld(:, c)
  end do
end subroutine vumat
